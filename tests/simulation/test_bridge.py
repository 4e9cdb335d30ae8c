"""The libsumo bridge: vehicle boxes follow SUMO, the ego goes where we put it."""

from __future__ import annotations

import math
import subprocess

import numpy as np
import pytest
from conftest import routes, sumo_tool, write_sumocfg

from ladfn_sumo.errors import LadfnError
from ladfn_sumo.simulation.bridge import SumoBridge, SumoConfig
from ladfn_sumo.simulation.network import load_network
from ladfn_sumo.simulation.scenario import load_scenario
from ladfn_sumo.simulation.vehicles import wrap_angle


@pytest.fixture
def curved_scene(tmp_path):
    """A 3-lane road bending through 90 degrees on a 60 m radius, a car ahead of the ego."""
    arc = " ".join(f"{60 * math.sin(a):.3f},{60 - 60 * math.cos(a):.3f}" for a in np.linspace(0, math.pi / 2, 30))
    (tmp_path / "n.nod.xml").write_text('<nodes><node id="a" x="0" y="0"/><node id="b" x="60" y="60"/></nodes>')
    (tmp_path / "n.edg.xml").write_text(
        f'<edges><edge id="main" from="a" to="b" numLanes="3" width="3.5" spreadType="center" shape="{arc}"/></edges>')
    subprocess.run([sumo_tool("netconvert"), "-n", str(tmp_path / "n.nod.xml"), "-e", str(tmp_path / "n.edg.xml"),
                    "-o", str(tmp_path / "n.net.xml"), "--offset.disable-normalization", "true"], check=True,
                   capture_output=True)
    routes(tmp_path,
           '<vehicle id="car" type="car" route="r" depart="0" departPos="35" departLane="0" departSpeed="8"/>')
    return load_scenario(write_sumocfg(tmp_path, "n.net.xml", "r.rou.xml"))


def _lane_distance_and_heading(shape: np.ndarray, point: np.ndarray) -> tuple[float, float]:
    seg = np.diff(shape, axis=0)
    t = np.clip(np.einsum("ij,ij->i", point - shape[:-1], seg) / np.einsum("ij,ij->i", seg, seg), 0, 1)
    foot = shape[:-1] + t[:, None] * seg
    best = np.argmin(np.linalg.norm(foot - point, axis=1))
    return float(np.linalg.norm(foot[best] - point)), math.atan2(seg[best, 1], seg[best, 0])


def test_box_centre_and_yaw_follow_the_sumo_vehicle_on_a_curve(curved_scene):
    lane = next(l for l in load_network(curved_scene.net_file).lanes if l.id == "main_0")
    with SumoBridge(curved_scene, SumoConfig(), seed=1) as bridge:
        for _ in range(40):
            bridge.step()
            box = bridge.box("car")
            distance, heading = _lane_distance_and_heading(lane.shape, np.array([box.x, box.y]))
            assert distance < 0.1  # the centre, not the bumper, sits on the lane's centre line
            assert abs(wrap_angle(box.yaw - heading)) < math.radians(3)
        import libsumo

        front = np.array(libsumo.vehicle.getPosition("car"))
        centre = np.array([box.x, box.y])
        assert np.linalg.norm(front - centre) == pytest.approx(box.length / 2, abs=1e-6)
        assert (box.length, box.width, box.height) == (4.5, 1.8, 1.5)
    assert box.speed > 1.0


def test_ego_goes_exactly_where_it_is_placed_and_sumo_sees_its_speed(curved_scene):
    with SumoBridge(curved_scene, SumoConfig(), seed=1) as bridge:
        start = bridge.box("ego")
        x, y = start.x, start.y
        for k in range(10):
            x += 0.6 * math.cos(start.yaw)
            y += 0.6 * math.sin(start.yaw)
            bridge.place_ego(x, y, start.yaw + 0.01 * k)
            events = bridge.step()
            ego = bridge.box("ego")
            assert not events.ego_removed
            assert (ego.x, ego.y) == pytest.approx((x, y), abs=1e-3)
            assert ego.yaw == pytest.approx(start.yaw + 0.01 * k, abs=1e-3)
        assert ego.speed == pytest.approx(6.0, abs=0.1)  # 0.6 m a 0.1 s step


def test_sumo_does_not_remove_vehicles_that_collide(curved_scene):
    with SumoBridge(curved_scene, SumoConfig(), seed=1) as bridge:
        car = bridge.box("car")
        for _ in range(20):  # drive the ego straight through the car
            car = bridge.box("car")
            bridge.place_ego(car.x, car.y, car.yaw)
            events = bridge.step()
            assert not events.teleported and not events.ego_removed
            assert "car" in {v.id for v in bridge.vehicles()}


def test_close_is_safe_twice_and_one_simulation_per_process(curved_scene):
    bridge = SumoBridge(curved_scene, SumoConfig(), seed=1)
    bridge.start()
    with pytest.raises(LadfnError, match="already open"):
        SumoBridge(curved_scene, SumoConfig(), seed=2).start()
    bridge.close()
    bridge.close()
    with SumoBridge(curved_scene, SumoConfig(), seed=2) as again:  # a fresh start works
        again.step()


def test_same_seed_same_traffic(tiny_scene):
    scenario = load_scenario(tiny_scene)
    tracks = []
    for _ in range(2):
        with SumoBridge(scenario, SumoConfig(), seed=7) as bridge:
            for _ in range(30):
                bridge.step()
            tracks.append(bridge.traffic())
    assert tracks[0] == tracks[1]


def test_a_lane_change_duration_is_given_once():
    from pydantic import ValidationError

    # its effect: tests/experiments/test_lane_changes
    assert SumoConfig().lane_change_duration == 3  # continuous lane changes by default
    # SUMO's own option in extra_args stands in for the default, not beside a value given here
    assert SumoConfig(extra_args=["--lanechange.duration", "2"]).extra_args == ["--lanechange.duration", "2"]
    with pytest.raises(ValidationError, match="give one of them"):
        SumoConfig(lane_change_duration=3, extra_args=["--lanechange.duration", "2"])
