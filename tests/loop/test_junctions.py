"""Routes through junctions: the route frame runs on through them, the car slows for the
turn, stops at red and goes at green, and neither method leaves the road or hits anyone;
on a straight road none of it changes anything (tests/loop/test_unchanged.py)."""

from __future__ import annotations

import json
import subprocess
import sys
import xml.etree.ElementTree as ET

import numpy as np
import pytest
from conftest import ROOT, sumo_tool

from ladfn_sumo.loop.route import LATERAL_LIMIT, LanePlan, Route, signal_says_stop
from ladfn_sumo.run import main as run_main
from ladfn_sumo.simulation.network import load_network, route_frame


@pytest.fixture(scope="module")
def grid(tmp_path_factory):
    """A 3 x 3 netgenerate grid, 80 m blocks, 2 lanes each way, lights where four roads meet;
    the ego's route (C0C1 C1B1 B1B2 B2A2) turns left, right and left, a car along it, two across."""
    folder = tmp_path_factory.mktemp("grid")
    subprocess.run([sumo_tool("netgenerate"), "--grid", "--grid.number", "3", "--grid.length", "80",
                    "--default.lanenumber", "2", "--tls.guess", "true", "--no-turnarounds", "true",
                    "-o", str(folder / "grid.net.xml")], check=True, capture_output=True)
    made = subprocess.run([sys.executable, str(ROOT / "tools" / "make_scenario.py"), "grid.net.xml", "--from", "C0C1",
                           "--to", "B2A2", "--random-traffic", "1", "--cross-traffic", "2", "--seed", "2",
                           "--out", "grid.sumocfg"], capture_output=True, text=True, cwd=folder)
    assert made.returncode == 0, made.stderr
    return folder


def test_the_route_frame_runs_on_through_the_junctions(grid):
    network = load_network(grid / "grid.net.xml")
    route = tuple(ET.parse(grid / "grid.rou.xml").getroot().find("route").get("edges").split())
    frame = route_frame(network, route, "grid")
    kinds = [section.junction for section in frame.sections]
    assert kinds == [False, True] * (len(route) - 1) + [False]  # an edge, a junction's way, an edge ...
    assert all(np.isclose(a.s1, b.s0) for a, b in zip(frame.sections, frame.sections[1:]))  # s without a gap
    s = np.linspace(0.0, frame.length, 400)
    back = frame.to_frenet(frame.to_world(np.column_stack([s, np.zeros_like(s)])))
    np.testing.assert_allclose(back[:, 0], s, atol=1e-6)  # the centre line is continuous: no jumps in s or Y
    np.testing.assert_allclose(back[:, 1], 0.0, atol=1e-6)
    turns = [section for section in frame.sections if section.junction]
    assert [{way.direction for way in section.connections} for section in turns] == [{"l"}, {"r"}, {"l"}]
    assert all(way.tls for section in turns for way in section.connections)  # lights on every crossing
    plan = LanePlan(frame, Route(10.0, frame.length - 40.0, frame.sections[0].lane_centres[0], 100.0),
                    frame.length - 1.0)
    inside = [plan.speed_at(0.5 * (section.s0 + section.s1)) for section in turns]
    assert max(inside) < 6.0 and plan.speed_at(30.0) > 8.0  # slow through the turns, not on the straight
    assert len(plan.stops) == len(turns)


def test_signals_say_stop_at_red_and_at_a_yellow_the_car_can_stop_for():
    assert signal_says_stop("r", 50.0, 8.0) and not signal_says_stop("G", 5.0, 8.0)
    assert signal_says_stop("y", 40.0, 8.0) and not signal_says_stop("y", 5.0, 8.0)  # too late to stop: go


@pytest.mark.parametrize("method", ["stanley", "ladfn"])
def test_both_methods_turn_left_and_right_through_the_lights(grid, tmp_path, method):
    out = tmp_path / method
    run_main([str(grid / "grid.sumocfg"), "--method", method, "--odometry", "oracle", "--out", str(out), "--quiet"])
    m = json.loads((out / "metrics.json").read_text())
    assert m["end_reason"] == "goal", m["end_reason"]
    assert m["red_run"] == 0 and m["junction_standstill_ticks"] == 0
    assert 0.5 < m["turn_lateral_accel_max"] <= LATERAL_LIMIT


def test_the_osm_sample_turns_right_at_its_signals(tmp_path):
    imported = subprocess.run([sys.executable, str(ROOT / "tools" / "import_osm.py"),
                               str(ROOT / "tools" / "osm" / "sample.osm"), "--out", str(tmp_path / "osm")],
                              capture_output=True, text=True)
    assert imported.returncode == 0, imported.stderr
    made = subprocess.run([sys.executable, str(ROOT / "tools" / "make_scenario.py"), "osm/osm.net.xml", "--poly",
                           "osm/osm.poly.xml", "--from", "1000#0", "--to=-1001#0", "--length", "120",
                           "--out", "osm.sumocfg"], capture_output=True, text=True, cwd=tmp_path)
    assert made.returncode == 0, made.stderr
    network = load_network(tmp_path / "osm" / "osm.net.xml")
    junction = route_frame(network, ("1000#0", "-1001#0"), "osm").sections[1]
    assert junction.junction and [way.direction for way in junction.connections] == ["r"]
    assert junction.connections[0].tls
    out = tmp_path / "run"
    run_main([str(tmp_path / "osm.sumocfg"), "--method", "ladfn", "--filter", "--odometry", "oracle", "--out", str(out),
              "--quiet"])
    m = json.loads((out / "metrics.json").read_text())
    assert m["end_reason"] == "goal" and m["red_run"] == 0 and m["turn_lateral_accel_max"] <= LATERAL_LIMIT


def test_a_route_that_turns_back_or_does_not_connect_is_refused(grid):
    from ladfn_sumo.scenes import authoring

    net = authoring.read_net(grid / "grid.net.xml")
    with pytest.raises(authoring.AuthoringError, match="U-turn"):
        authoring.check_route([net.getEdge("A0A1"), net.getEdge("A1A0")])
    with pytest.raises(authoring.AuthoringError, match="no car lane of edge A0A1 leads to B2C2"):
        authoring.check_route([net.getEdge("A0A1"), net.getEdge("B2C2")])
    authoring.check_route([net.getEdge("A0A1"), net.getEdge("A1B1")])  # a right turn: fine
    network = load_network(grid / "grid.net.xml")
    with pytest.raises(Exception, match="no car lane of the one leads to the other"):
        route_frame(network, ("A0A1", "B2C2"), "grid")


def test_the_benchmarks_routes_are_fixed_by_their_seed_and_turn(tmp_path):
    from ladfn_sumo.experiments import junctions

    nets = junctions.networks(tmp_path / "networks", ROOT)
    first = [junctions.draw(0, k, nets) for k in range(6)]
    assert first == [junctions.draw(0, k, nets) for k in range(6)]
    assert first != [junctions.draw(1, k, nets) for k in range(6)]
    assert [spec.network for spec in first] == ["grid", "grid", "osm"] * 2
    assert all(any(t in "lr" for t in spec.turns) for spec in first)
    cfg = junctions.write(first[0], nets, tmp_path / "routes")
    vehicles = ET.parse(cfg.with_suffix("").with_suffix(".rou.xml")).getroot().findall("vehicle")
    assert len(vehicles) == 1 + 2 + 3  # the ego, two along its route, three across its junctions
    rows = [{"odometry": "oracle", "label": "LADFN", "end_reason": e, "red_met": 1, "red_stopped": 1, "red_run": 0,
             "junction_standstill_ticks": 0, "turn_lateral_accel_max": a, "avg_drift_m": 0.0}
            for e, a in (("goal", 2.1), ("road departure", 3.4))]
    table = junctions.summary_markdown(rows, 3.0)
    assert "| oracle | LADFN | 2 | 1 | 0 | 1 | 0 | 2 | 2 | 0 | 0 | 3.40 (over 3) |" in table


def test_out_of_a_tight_right_turn_the_car_straightens_before_it_speeds_up(tmp_path):
    """Route 7 of the benchmark's seed 0 (the 4 x 4 grid, C3D3 D3D2 D2C2, a right turn from
    the right lane): accelerating while still turning at 30-50 deg/s, Vanilla Stanley ran
    wide and its correction left the road 93 m in; the speed now waits for the car's own
    bend through the junction and just after it (route.EXIT) — its sharpest over the last second
    (route.SETTLE): the wheels pass through straight in the swing back, and a car that sped up
    there left the road 95 m in — and there the steering is bounded by the lateral
    acceleration: the swing back out of the turn reached 4 m/s^2 without it."""
    from ladfn_sumo.experiments import junctions

    nets = junctions.networks(tmp_path / "networks", ROOT)
    spec = junctions.draw(0, 7, nets)
    assert spec.edges == ("C3D3", "D3D2", "D2C2") and "r" in spec.turns
    out = tmp_path / "run"
    run_main([str(junctions.write(spec, nets, tmp_path / "routes")), "--method", "stanley", "--odometry", "oracle",
              "--out", str(out), "--quiet"])
    m = json.loads((out / "metrics.json").read_text())
    assert m["end_reason"] == "goal" and m["turn_lateral_accel_max"] <= LATERAL_LIMIT
    trace = np.genfromtxt(out / "trace.csv", delimiter=",", names=True)
    # out of the junction (s 85-100 m) the swing back, from the trace's own speed and yaw rate: at under 6 m/s (before
    # the speed cap the car was at 7 m/s there and left the road) and within the bound (before the steering's: 4 m/s^2)
    swing = (trace["s_m"] > 85.0) & (trace["s_m"] < 100.0)
    assert np.max(trace["speed_ms"][swing]) < 6.0
    assert np.max(np.abs(trace["speed_ms"] * np.radians(trace["yaw_rate_deg_s"]))[swing]) <= LATERAL_LIMIT


def test_ladfn_hands_back_before_a_junction_from_its_own_lane_and_waits_there_for_a_gap(tmp_path):
    # the route turns left first: only the left lane leads on. LADFN in the right lane is handed back to the
    # route's lanes early enough that the move across begins ahead of it, and a van beside it in the left lane
    # holds it back before the move, as a lane change the route plans is held (REJOIN)
    from ladfn_sumo.config import load_config
    from ladfn_sumo.control.vehicle import BicycleState
    from ladfn_sumo.loop.route import change_length, stop_speed
    from ladfn_sumo.loop.stages import REJOIN, Decider, Estimate
    from ladfn_sumo.planning.planner import Planner
    from ladfn_sumo.simulation.vehicles import VehicleBox

    subprocess.run([sumo_tool("netgenerate"), "--grid", "--grid.number", "3", "--grid.length", "200",
                    "--default.lanenumber", "2", "--tls.guess", "true", "--no-turnarounds", "true",
                    "-o", str(tmp_path / "grid.net.xml")], check=True, capture_output=True)
    frame = route_frame(load_network(tmp_path / "grid.net.xml"), ("C0C1", "C1B1", "B1B2"), "grid")
    edge, junction = frame.sections[:2]
    right, left = edge.lane_centres
    assert {way.from_index for way in junction.connections} == {1}  # the left turn: from the left lane only
    config = load_config(None, {"run": {"method": "ladfn"}})
    length = 4.5
    begin = edge.s1 - 5.0 - change_length(edge)  # where the move to the left lane begins

    def at(s, y, speed=8.0):
        (x, yw), ahead = frame.to_world(np.array([[s, y], [s + 1.0, y]]))
        yaw = float(np.arctan2(*(ahead - (x, yw))[::-1]))
        return Estimate.at_rest(VehicleBox("ego", x, yw, yaw, length, 1.9, 1.5, speed)), \
            BicycleState(x, yw, yaw, speed), yaw

    def decide(traffic):
        plan = LanePlan(frame, Route(5.0, frame.length - 40.0, left, 100.0), frame.length - 1.0)
        decider = Decider(config, Planner(config.planner), plan, 8.0, length, {"planner": 0.0})
        seen, car, _ = at(begin - REJOIN - 25.0, right)
        assert decider(10.0, seen, car, ()).path is not decider.lanes.path  # far from the junction: its own plan
        front = begin - REJOIN + 1.0 - 0.5 * length  # the front just past the hand-back point
        seen, car, yaw = at(front, right)
        boxes = tuple(VehicleBox(f"van{k}", *frame.to_world(np.array([[front + dx, left]]))[0], yaw, 6.0, 2.1, 2.6, 8.0)
                      for k, dx in enumerate(traffic))
        return decider, decider(10.1, seen, car, boxes), front + 0.5 * length

    decider, free, front = decide(())
    assert free.path is decider.lanes.path  # handed back ...
    (change,) = decider.lanes.changes[:1]
    assert change.before == right and change.after == left and change.begin > front + 10.0  # ... from its own lane
    y_now = frame.to_frenet(decider.lanes.path.position(np.array([0.0])))[0, 1]
    assert abs(y_now - right) < 0.1  # the path starts where the car is, not in the route's lane
    assert free.speed > 7.0
    _, held, _ = decide((0.0,))  # a van beside it in the left lane
    assert held.speed <= stop_speed(change.begin - front - 1.0) + 1e-6 < 7.0


def test_in_a_turn_the_wheels_turn_no_further_than_the_lateral_limit_allows_at_the_speed():
    # a path bending at 10 m radius, the car on it at 8 m/s: Stanley asks for more than the limit allows; within a
    # turn the angle is bounded so that v^2 tan(steer) / wheelbase stays within the limit — checked on the bicycle's
    # own yaw rate
    from ladfn_sumo.config import load_config
    from ladfn_sumo.control.spline import ArcSpline
    from ladfn_sumo.control.vehicle import BicycleState
    from ladfn_sumo.loop.stages import Actuator, Command, Estimate
    from ladfn_sumo.simulation.vehicles import VehicleBox

    config = load_config(None, {"stanley": {"max_steer_rate": 100.0}})  # the wheels reach the command in a step
    bend = np.radians(np.linspace(0.0, 90.0, 40))
    path = ArcSpline(np.column_stack([10.0 * np.sin(bend), 10.0 - 10.0 * np.cos(bend)]))
    car = BicycleState(0.0, 0.0, 0.0, 8.0)
    seen = Estimate.at_rest(VehicleBox("ego", 0.0, 0.0, 0.0, 4.5, 1.9, 1.5, 8.0))
    free = Actuator(config, 0.1, {"control": 0.0})(Command(path, 8.0), seen, car)
    held = Actuator(config, 0.1, {"control": 0.0})(Command(path, 8.0, LATERAL_LIMIT), seen, car)
    wheelbase = config.stanley.wheelbase
    assert free.speed ** 2 * np.tan(free.steer) / wheelbase > 1.1 * LATERAL_LIMIT  # unbounded: beyond it
    assert held.speed ** 2 * np.tan(held.steer) / wheelbase == pytest.approx(LATERAL_LIMIT, rel=1e-6)
    assert abs(held.speed * np.radians(np.degrees(held.yaw - car.yaw)) / 0.1) <= LATERAL_LIMIT
