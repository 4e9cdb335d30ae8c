"""The road edges the loop shows LADFN's planner: nearer by a clearance that may grow with the
distance driven (room for odometry's lateral error, which only accumulates), never closer
together than one lane."""

from __future__ import annotations

import pytest

from ladfn_sumo.loop.stages import shown_edges
from ladfn_sumo.planning.planner import PlannerConfig
from ladfn_sumo.simulation.network import RoadSection

THREE = RoadSection("road", 0.0, 500.0, 5.25, -5.25, (-3.5, 0.0, 3.5))  # three lanes of 3.5 m
TWO = RoadSection("road", 0.0, 500.0, 3.5, -3.5, (-1.75, 1.75))


def test_a_fixed_clearance_is_the_same_everywhere_to_the_bit():
    pc = PlannerConfig()
    for driven in (0.0, 120.0, 5000.0):
        assert shown_edges(THREE, pc, driven) == (5.25 - pc.edge_clearance, -5.25 + pc.edge_clearance)


def test_a_growing_clearance_grows_with_the_distance_driven():
    pc = PlannerConfig(edge_clearance=0.5, edge_clearance_growth=0.0035)
    left, right = shown_edges(THREE, pc, 200.0)
    assert left == pytest.approx(5.25 - 1.2) and right == pytest.approx(-5.25 + 1.2)  # 0.5 + 0.7 m
    assert shown_edges(THREE, pc, -3.0) == shown_edges(THREE, pc, 0.0) == (4.75, -4.75)  # behind the start: the base


@pytest.mark.parametrize("section", [THREE, TWO])
def test_it_never_leaves_less_than_one_lane_between_the_edges(section):
    pc = PlannerConfig(edge_clearance=0.5, edge_clearance_growth=0.01)
    left, right = shown_edges(section, pc, 10_000.0)
    assert left - right == pytest.approx(3.5) and left + right == pytest.approx(0.0)
