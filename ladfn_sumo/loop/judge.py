"""The judge: after each tick, on the *true* pose, whether the run ends and why.

A run ends when SUMO removes the ego, on a collision with traffic (``collision``: the true
ego box against the traffic boxes, ``geometry.boxes_overlap``, the planner's MDP's test
too) or with the static world (``collision_static``: against the footprints of
buildings, tree trunks and poles), on a road departure (the true centre off the drivable
area: beyond a road edge of its section and outside the junctions the route crosses), at
the goal, or on timeout. It also measures the smallest box-to-box gap between the ego and
any vehicle, and counts the signals: the red lights the car met (within ``MET`` metres of
a stop line while red), those it stood still at, the ones it ran (its front crossed the
line at red) and the ticks it stood still inside a junction.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from shapely.geometry import Polygon

from ladfn_sumo.control.vehicle import BicycleState
from ladfn_sumo.cosim import Tick
from ladfn_sumo.geometry import boxes_overlap
from ladfn_sumo.loop.route import EXIT, StopLine
from ladfn_sumo.simulation.network import RouteFrame
from ladfn_sumo.world.parts import StaticFootprints


@dataclass(frozen=True)
class Verdict:
    along: float  # [m] the true ego's arc length on the route frame
    gap: float  # [m] smallest box-to-box gap to a vehicle this tick (nan: none seen, or not judged)
    end_reason: str | None = None  # None: the run goes on
    hit: str | None = None  # what a collision struck: "vehicle <id>", "building <id>", "tree …", "pole …"


MET = 15.0  # [m] before a stop line, where a red light counts as met


class Judge:
    def __init__(self, frame: RouteFrame, goal: float, timeout: float, size: tuple[float, float],
                 footprints: StaticFootprints, stops: list[StopLine] | tuple = ()) -> None:
        self.frame = frame
        self.goal = goal  # [m] arc length of the goal
        self.timeout = timeout  # [s]
        self.length, self.width = size  # [m] the ego's box
        self.footprints = footprints
        self.stops = tuple(stops)
        self.min_gap = math.inf  # [m] over the run so far
        self.signals = {"red_met": 0, "red_stopped": 0, "red_run": 0, "junction_standstill_ticks": 0,
                        "turn_lateral_accel_max": 0.0}  # [m/s^2] the largest |speed x yaw rate| in a turn
        # the turns: each junction the route crosses and the EXIT metres after it, where the car straightens
        self._turns = [(s.s0, s.s1 + EXIT) for s in frame.sections if s.junction]
        self._met: set[int] = set()
        self._stopped: set[int] = set()
        self._front = -math.inf  # [m] the front's arc length a tick ago
        self._last: tuple[float, float] | None = None  # (time, yaw) a tick ago

    def __call__(self, t: float, car: BicycleState, tick: Tick) -> Verdict:
        along, lateral = self.frame.to_frenet([[car.x, car.y]])[0]
        if self.frame.junctions:
            self._junctions(t, along, car, tick.signals)
        if tick.events.ego_removed:
            return Verdict(along, math.nan, "sumo: ego removed")
        mine = footprint(car.x, car.y, car.yaw, self.length, self.width)
        gaps = [mine.distance(footprint(v.x, v.y, v.yaw, v.length, v.width)) for v in tick.traffic]
        self.min_gap = min([self.min_gap] + gaps)
        gap = min(gaps) if gaps else math.nan
        box = (car.x, car.y, car.yaw, self.length, self.width)
        for v in tick.traffic:
            if boxes_overlap(box, (v.x, v.y, v.yaw, v.length, v.width)):
                return Verdict(along, gap, "collision", f"vehicle {v.id}")
        struck = self.footprints.struck(mine)
        if struck is not None:
            return Verdict(along, gap, "collision_static", f"{struck.label} {struck.id}")
        section = self.frame.section(along)
        if not section.edge_right <= lateral <= section.edge_left and not self.frame.in_junction(car.x, car.y):
            return Verdict(along, gap, "road departure")
        if along >= self.goal:
            return Verdict(along, gap, "goal")
        if t >= self.timeout:
            return Verdict(along, gap, "timeout")
        return Verdict(along, gap)


    def _junctions(self, t: float, along: float, car: BicycleState, signals: dict[str, str]) -> None:
        """What the route's junctions asked of the car and got: its signals (below) and how
        hard it turned in them (and in the ``EXIT`` metres after each)."""
        if self._last is not None and any(s0 <= along <= s1 for s0, s1 in self._turns):
            rate = math.remainder(car.yaw - self._last[1], 2 * math.pi) / max(t - self._last[0], 1e-9)
            self.signals["turn_lateral_accel_max"] = round(max(self.signals["turn_lateral_accel_max"],
                                                               abs(car.speed * rate)), 3)
        self._last = (t, car.yaw)
        self._signals(along, car, signals)

    def _signals(self, along: float, car: BicycleState, signals: dict[str, str]) -> None:
        front = along + 0.5 * self.length
        standing = car.speed < 0.1
        for k, stop in enumerate(self.stops):
            state = signals.get(stop.tls, "")
            red = 0 <= stop.link < len(state) and state[stop.link] in "rRu"
            if red and stop.s - MET <= front <= stop.s and k not in self._met:
                self._met.add(k)
                self.signals["red_met"] += 1
            if red and standing and stop.s - MET <= front <= stop.s and k not in self._stopped:
                self._stopped.add(k)
                self.signals["red_stopped"] += 1
            if red and self._front < stop.s <= front:
                self.signals["red_run"] += 1
        if standing and self.frame.section(along).junction:
            self.signals["junction_standstill_ticks"] += 1
        self._front = front


def footprint(x: float, y: float, yaw: float, length: float, width: float) -> Polygon:
    """A box's outline in the ground plane (centre x, y, heading yaw)."""
    c, s = math.cos(yaw), math.sin(yaw)
    corners = [(dx * length / 2, dy * width / 2) for dx, dy in ((1, 1), (1, -1), (-1, -1), (-1, 1))]
    return Polygon([(x + c * a - s * b, y + s * a + c * b) for a, b in corners])
