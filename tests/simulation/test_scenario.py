"""Bad scenario files stop with one sentence that names the file and the fix."""

from __future__ import annotations

import subprocess
import sys

import pytest
from conftest import ROOT, SCENE3, routes, straight_network, write_sumocfg

from ladfn_sumo.errors import ScenarioError
from ladfn_sumo.simulation.scenario import load_scenario


def test_scene3_loads_with_its_ego_and_run_length():
    scenario = load_scenario(SCENE3)
    assert scenario.ego_id == "ego"
    assert scenario.ego_route == ("main",)
    assert scenario.run_length == 200.0
    assert len(scenario.additional_files) == 1


def test_missing_sumocfg_names_the_file(tmp_path):
    with pytest.raises(ScenarioError, match="nope.sumocfg: scenario file not found"):
        load_scenario(tmp_path / "nope.sumocfg")


def test_malformed_sumocfg_names_the_file(tmp_path):
    cfg = tmp_path / "bad.sumocfg"
    cfg.write_text("<configuration><input><net-file value='x'/>")
    with pytest.raises(ScenarioError, match=r"bad.sumocfg: is not well-formed XML"):
        load_scenario(cfg)


def test_route_without_ego_says_how_to_mark_one(tmp_path):
    straight_network(tmp_path)
    routes(tmp_path, '<vehicle id="v" type="car" route="r" depart="0"/>', ego=False)
    cfg = write_sumocfg(tmp_path, "n.net.xml", "r.rou.xml")
    with pytest.raises(ScenarioError) as err:
        load_scenario(cfg)
    message = str(err.value)
    assert str(cfg) in message and 'key="ladfn.ego" value="true"' in message
    assert "\n" not in message


def test_missing_network_file_is_named(tmp_path):
    routes(tmp_path, "")
    cfg = write_sumocfg(tmp_path, "absent.net.xml", "r.rou.xml")
    with pytest.raises(ScenarioError, match="absent.net.xml, which does not exist"):
        load_scenario(cfg)


def test_network_that_would_crash_sumo_is_refused(tmp_path):
    (tmp_path / "n.net.xml").write_text("<net><foo/></net>")
    routes(tmp_path, "")
    cfg = write_sumocfg(tmp_path, "n.net.xml", "r.rou.xml")
    with pytest.raises(ScenarioError, match="n.net.xml: is not a SUMO network"):
        load_scenario(cfg)


def test_ego_route_on_unknown_edge_is_refused(tmp_path):
    straight_network(tmp_path)
    routes(tmp_path, "", edges="elsewhere")
    with pytest.raises(ScenarioError, match="r.rou.xml: the ego's route uses edge 'elsewhere'"):
        load_scenario(write_sumocfg(tmp_path, "n.net.xml", "r.rou.xml"))


def test_bad_run_length_is_refused(tmp_path):
    straight_network(tmp_path)
    path = routes(tmp_path, "")
    path.write_text(path.read_text().replace('value="60.0"', 'value="-3"'))
    with pytest.raises(ScenarioError, match='ladfn.run_length="-3" must be a positive number'):
        load_scenario(write_sumocfg(tmp_path, "n.net.xml", "r.rou.xml"))


def test_preview_tool_reports_bad_input_in_one_line(tmp_path):
    done = subprocess.run([sys.executable, str(ROOT / "tools" / "preview_world.py"), str(tmp_path / "x.sumocfg")],
                          capture_output=True, text=True)
    assert done.returncode != 0
    assert done.stderr.strip().count("\n") == 0 and "x.sumocfg" in done.stderr
    assert "Traceback" not in done.stderr


def test_route_frame_of_the_curved_scene_agrees_with_shapely():
    """(X, Y) of points near scene 2's curved centre line: X is shapely's projection, |Y|
    the distance to the line, Y > 0 left of it; to_world inverts it."""
    import numpy as np
    import shapely

    from ladfn_sumo.simulation.network import load_network, route_frame

    scenario = load_scenario(ROOT / "scenarios" / "v1" / "scene2.sumocfg")
    frame = route_frame(load_network(scenario.net_file), scenario.ego_route, scenario.net_file)
    line = shapely.LineString(frame.points)
    rng = np.random.default_rng(0)
    s = rng.uniform(1.0, frame.length - 1.0, 500)
    lateral = rng.uniform(-6.0, 6.0, 500)  # within a road's half width: the nearest point is unique
    xy = frame.to_world(np.column_stack([s, lateral]))
    frenet = frame.to_frenet(xy)
    points = shapely.points(xy)
    assert np.allclose(frenet[:, 0], shapely.line_locate_point(line, points), atol=1e-6)
    assert np.allclose(np.abs(frenet[:, 1]), shapely.distance(line, points), atol=1e-6)
    heading = frame.heading(frenet[:, 0])
    left = np.column_stack([-np.sin(heading), np.cos(heading)])
    foot = np.column_stack([shapely.get_x(shapely.line_interpolate_point(line, frenet[:, 0])),
                            shapely.get_y(shapely.line_interpolate_point(line, frenet[:, 0]))])
    assert np.all(np.sign(np.einsum("ij,ij->i", xy - foot, left)) == np.sign(frenet[:, 1]))
    assert np.allclose(frame.to_frenet(frame.to_world(frenet)), frenet, atol=1e-9)


def test_a_scripted_lane_change_moves_by_its_offset_with_the_heading_of_its_path():
    """ScriptedEgo.shifts: Y moves by ``by`` over ``over`` metres; the heading is the rear
    axle's path's own (checked by finite differences of its positions: a rolling car), straight
    before and after."""
    import math

    import numpy as np

    from ladfn_sumo.simulation.network import load_network, route_frame
    from ladfn_sumo.simulation.scripted import ScriptedEgo

    scenario = load_scenario(SCENE3)
    frame = route_frame(load_network(scenario.net_file), scenario.ego_route, scenario.net_file)
    ego = ScriptedEgo(frame, 20.0, 0.0, 8.0, ramp=2.0, shifts=((40.0, 3.5, 15.0),))
    assert ego.offset(39.0) == (0.0, 0.0) and ego.offset(56.0) == (3.5, 0.0)
    assert max(ego.offset(d)[1] for d in np.linspace(40, 55, 301)) == pytest.approx(3.5 * math.pi / 2 / 15, rel=1e-4)
    t = np.arange(0.0, 12.0, 0.01)
    poses = np.array([ego.pose(k) for k in t])
    rear = poses[:, :2] - 0.5 * ego.wheelbase * np.column_stack([np.cos(poses[:, 2]), np.sin(poses[:, 2])])
    direction = np.arctan2(np.diff(rear[:, 1]), np.diff(rear[:, 0]))[300:]  # once moving
    assert np.allclose(direction, 0.5 * (poses[300:-1, 2] + poses[301:, 2]), atol=1e-3)  # the ends: a curvature step
    s, lateral = frame.to_frenet(rear[-1:])[0]
    assert lateral == pytest.approx(3.5, abs=0.01) and poses[-1, 2] == pytest.approx(frame.heading(np.array([s]))[0])
