"""A seeded family of short traffic situations for judging planners in the closed loop.

Situation ``k`` of family seed ``S`` is drawn from ``numpy.random.default_rng([S, k])``
alone, so any one can be rebuilt and rerun by itself. Each is an ordinary scenario
folder: one road written as netconvert's plain XML and built with ``netconvert``
(2-4 lanes of 3.5 m, straight or curved by up to 60 degrees over its length), a row of
buildings on the left, the right, both sides or neither (SUMO polygons, so the planner
has a reason to move sideways; the world's procedural dressing adds its own further
out), and the ego with 1-3 cars and vans written by
``simulation.authoring`` (``tools/make_scenario.py``'s code): ahead, beside and behind
(fronts from 25 m behind to 35 m ahead of the ego's), in any lane, 4-11 m/s against
the ego's 8 m/s cruise, everything from rest. About a third of the vehicles change
lanes: they start in a lane left of the rightmost with SUMO's keep-right and speed-gain
urges raised, so SUMO moves them right (across the ego's lane, often) as soon as there
is room. The run is 60-100 m.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ladfn_sumo.geometry import Polyline
from ladfn_sumo.scenes import authoring
from ladfn_sumo.scenes.authoring import GOAL_MARGIN, Traffic
from ladfn_sumo.scenes.road import LANE_WIDTH, building_poly, centre_line, write_road

CRUISE = 8.0  # [m/s] the ego's
LANE_CHANGERS = 0.35  # share of vehicles that change lanes (when not in the rightmost lane)
SIDES = ("left", "right", "both", "none")


@dataclass(frozen=True)
class Situation:
    name: str  # s<k>, zero-padded
    seed: int  # the family's
    index: int
    lanes: int
    curve_deg: float  # heading change over the road, + = left
    run_length: float  # [m]
    ego_lane: int  # lane index, 0 = rightmost
    buildings: str  # one of SIDES
    traffic: tuple[Traffic, ...]

    def describe(self) -> str:
        shape = "straight" if abs(self.curve_deg) < 1.0 else f"curve {self.curve_deg:+.0f} deg"
        cars = ", ".join(f"{t.type} lane {t.lane:+d} gap {t.gap:+.0f} m {t.speed:g} m/s{' lc' if t.keep_right else ''}"
                         for t in self.traffic)
        return (f"{self.name}: {self.lanes} lanes, {shape}, {self.run_length:.0f} m, ego lane {self.ego_lane}, "
                f"buildings {self.buildings}; {cars}")


def draw(seed: int, index: int) -> Situation:
    rng = np.random.default_rng([seed, index])
    lanes = int(rng.integers(2, 5))
    curve = 0.0 if rng.uniform() < 0.5 else float(rng.choice([-1, 1]) * rng.uniform(15.0, 60.0))
    run_length = round(float(rng.uniform(60.0, 100.0)), 1)
    ego_lane = int(rng.integers(lanes))
    buildings = str(rng.choice(SIDES))
    count = int(rng.integers(1, 4))
    traffic: list[Traffic] = []
    for _ in range(500):
        if len(traffic) == count:
            break
        lane = int(rng.integers(lanes))
        kind = str(rng.choice(["car", "van"]))
        gap = round(float(rng.uniform(-25.0, 35.0)), 1)
        speed = round(float(rng.uniform(4.0, 11.0)), 1)
        changes = lane > 0 and rng.uniform() < LANE_CHANGERS
        taken = [(ego_lane, 0.0)] + [(ego_lane + t.lane, t.gap) for t in traffic]
        if all(lane != other or abs(gap - at) >= 9.0 for other, at in taken):
            traffic.append(Traffic(kind, lane - ego_lane, gap, speed, keep_right=10.0 if changes else None))
    return Situation(f"s{index:03d}", seed, index, lanes, round(curve, 1), run_length, ego_lane, buildings,
                     tuple(traffic))


def write(situation: Situation, folder: Path, netconvert: str) -> Path:
    """The situation's files in ``folder``; returns its .sumocfg."""
    folder.mkdir(parents=True, exist_ok=True)
    name = situation.name
    length = situation.run_length + GOAL_MARGIN + 60.0  # the start (<= 35 m in) and the margin beyond the goal
    centre = centre_line(length, situation.curve_deg)
    net = write_road(folder, name, centre, situation.lanes, netconvert)
    poly = folder / f"{name}.poly.xml"
    poly.write_text(_buildings(centre, situation, np.random.default_rng([situation.seed, situation.index, 1])))
    sumocfg = folder / f"{name}.sumocfg"
    route = list(authoring.read_net(net).getEdges())
    authoring.write_scenario(sumocfg, net, [poly], route, situation.run_length, list(situation.traffic), CRUISE,
                             situation.ego_lane)
    return sumocfg


def _buildings(centre: np.ndarray, situation: Situation, rng: np.random.Generator) -> str:
    """Rows of buildings 3-8 m beyond the road's edge on the chosen side(s)."""
    half = 0.5 * situation.lanes * LANE_WIDTH
    sides = {"left": (1,), "right": (-1,), "both": (1, -1), "none": ()}[situation.buildings]
    line = Polyline(centre)
    lines = []
    for side in sides:
        setback = float(rng.uniform(3.0, 8.0))
        at = float(rng.uniform(0.0, 6.0))
        while at < line.length - 12.0:
            size, depth = float(rng.uniform(10.0, 16.0)), float(rng.uniform(8.0, 12.0))
            near, far = half + setback, half + setback + depth
            corners = line.beside([at, at + size, at + size, at], side * np.array([near, near, far, far]))
            lines.append(building_poly(f"b{len(lines)}", corners, rng.uniform(8.0, 20.0)))
            at += size + float(rng.uniform(2.0, 6.0))
    return ('<?xml version="1.0" encoding="UTF-8"?>\n<!-- written by ladfn_sumo.scenes.situations -->\n'
            "<additional>\n" + "".join(lines) + "</additional>\n")
