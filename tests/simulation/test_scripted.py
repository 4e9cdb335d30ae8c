"""The scripted ego (open-loop drives: the calibration, the benchmarks) turns through a bend
drawn as a polyline at the bend's rate, not by each segment's angle at its vertices."""

import math
from pathlib import Path

import numpy as np

from ladfn_sumo.simulation.network import load_network, route_frame
from ladfn_sumo.simulation.scripted import ScriptedEgo

ROOT = Path(__file__).resolve().parents[2]


def _ego(net: str) -> ScriptedEgo:
    network = load_network(ROOT / "networks" / "calib" / net)
    return ScriptedEgo(route_frame(network, ("main",), net), 30.0, 0.0, 8.0)


def test_through_a_polyline_bend_the_yaw_turns_at_the_bends_rate():
    """The bare bend (60 m radius, drawn every 1.5 deg): at 8 m/s the yaw turns 7.6 deg/s;
    each 0.1 s tick turns within 10 % of that, where the segments' own headings would jump
    1.5 deg at a vertex and stand still between."""
    ego = _ego("calib_bend.net.xml")
    t = np.arange(8.0, 14.0, 0.1)  # in the bend: 50 m of straight from 30 m, then 94 m of arc
    turns = np.degrees(np.diff(np.unwrap([ego.pose(tau)[2] for tau in t])))
    rate = math.degrees(8.0 / 60.0) * 0.1
    assert np.all(np.abs(turns - rate) < 0.1 * rate), turns


def test_on_a_straight_road_the_yaw_is_the_roads():
    ego = _ego("calib.net.xml")
    assert all(ego.pose(tau)[2] == 0.0 for tau in np.arange(0.0, 15.0, 0.1))
