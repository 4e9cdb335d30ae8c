"""The ego's route as the loop drives it: the start and the goal on the route frame, the
lanes it takes (through the junctions, on a lane that leads on), the speed the path ahead
allows, and the signals at its stop lines.

- The lane path (Vanilla Stanley's, and LADFN's while it holds): the start lane's centre
  on each edge, or the nearest lane that leads on to the route's next edge — changed to
  along a raised cosine over up to ``CHANGE`` metres before the junction — and through a
  junction the internal lane SUMO's own vehicles take.
- Speed for the path ahead: at most sqrt(a_lat / |curvature|) on each metre of the lane
  path, and no faster than the steering can build a bend's curvature (the wheels turn at
  ``stanley.max_steer_rate``), reached from behind at the braking rate ``BRAKE`` (a
  backward pass), so the car slows before a bend, not in it. It plans with ``CURVE_ACCEL``
  2 m/s^2 to stay below ``LATERAL_LIMIT`` 3 m/s^2 (0.3 g, the upper end of the lateral
  accelerations everyday drivers accept in bends, 0.2-0.3 g) with the margin Stanley's
  transients need. On a straight road, or a bend of the five scenes' radii (>= 95 m),
  the limit is above every speed the loop commands, so it changes nothing there.
- Signals: the stop line of each junction the route crosses, with its traffic light and
  link index (from the network); the state is SUMO's own, read each tick.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from ladfn_sumo.control.spline import ArcSpline
from ladfn_sumo.simulation.network import Connection, RoadSection, RouteFrame

CURVE_ACCEL = 2.0  # [m/s^2] the lateral acceleration the profile plans a bend with ...
LATERAL_LIMIT = 3.0  # [m/s^2] ... below this bound (0.3 g), the margin left for the tracking's transients
BRAKE = 1.5  # [m/s^2] the braking rate the speed profile and the stops plan with (the speed controller lags)
# [m] through a junction and this far after it the turn goes on: the speed waits for the car to straighten and
# the steering is bounded by LATERAL_LIMIT (loop.stages). Out of a tight turn the path ahead is straight, but a car
# still turning at 30-50 deg/s that speeds up runs wide and Stanley's correction left the road (the junction
# benchmark, oracle: 2 of 30 routes); with the speed cap alone its swing back still reached 4 m/s^2
# (docs/closed-loop.md)
EXIT = 20.0
# [s] ... and the speed waits for the car's sharpest bend over this long: in the swing back out of a tight turn the
# wheels pass through straight, and a car that sped up there swung wider still (route 7 of the benchmark: it left
# the road 95 m in, yawing back at 30 deg/s at 5.6 m/s)
SETTLE = 1.0
CHANGE = 40.0  # [m] the longest lane change to a lane that leads on, before a junction
STEP = 2.0  # [m] between the lane path's points on an edge
SPAN = 3.0  # [m] either side of a point, over which the path's curvature is measured
ENTRY = 6.0  # [m] either side, over which its change is (the steering takes ~1.3 s to a tight bend's angle)


@dataclass(frozen=True)
class StopLine:
    """Where the route enters a signalled junction."""

    s: float  # [m] on the route frame
    tls: str  # the traffic light
    link: int  # the route's link in its state string
    junction: str


@dataclass(frozen=True)
class Route:
    """The ego's task on its route frame."""

    start: float  # [m] arc length of the ego's start
    goal: float  # [m] arc length of the goal
    lane: float  # [m] Y of the start lane's centre
    timeout: float  # [s]


class LanePlan:
    """The lane path through the route, its speed limits and its stop lines."""

    def __init__(self, frame: RouteFrame, route: Route, end: float, curvature_rate: float = math.inf) -> None:
        """``curvature_rate`` [1/(m s)]: how fast the car's steering can change its path's curvature."""
        self.frame, self.curvature_rate, self.route, self.end = frame, curvature_rate, route, end
        s = np.arange(route.start - 5.0, end, STEP)
        points, along, self.stops = [], [], []
        lanes = self._lanes(route)
        for k, section in enumerate(frame.sections):
            last = k == len(frame.sections) - 1
            if section.junction:
                way = lanes[k]
                if way is None or not section.s0 < end or section.s1 < s[0]:
                    continue
                points.append(way.via)
                along.append(frame.to_frenet(way.via)[:, 0])
                if way.tls is not None:
                    self.stops.append(StopLine(section.s0, way.tls, way.link, way.junction))
                continue
            here = s[(s >= section.s0) & ((s < section.s1) | last)]
            if len(here):
                points.append(frame.to_world(np.column_stack([here, lanes[k](here)])))
                along.append(here)
        self.changes = [line.change for line in lanes if callable(line) and line.change is not None]
        points, along = np.vstack(points), np.concatenate(along)
        keep = np.r_[True, np.linalg.norm(np.diff(points, axis=0), axis=1) > 1e-3]  # as ArcSpline keeps them
        self.path = ArcSpline(points[keep])
        self.along = along[keep]  # [m] frame arc length of each of the path's points
        self.offsets = frame.to_frenet(self.path.position(self.path.s))[:, 1]  # [m] Y of each of its knots
        self._limits: np.ndarray | None = None

    def rejoined(self, s: float, y: float) -> LanePlan:
        """The lane path from the lane nearest Y ``y`` at arc length ``s`` on: where LADFN hands
        the car back to the route's lanes before a junction, its move to a lane that leads on
        is one of ``changes``, yielded to as the route's own are."""
        return LanePlan(self.frame, replace(self.route, start=s, lane=y), self.end, self.curvature_rate)

    def _lanes(self, route: Route) -> list:
        """Per section: Y of the lane path over s (an edge), or the way taken (a junction)."""
        sections = self.frame.sections
        index = int(np.argmin([abs(c - route.lane) for c in self.frame.section(route.start).lane_centres]))
        out: list = [None] * len(sections)
        for k, section in enumerate(sections):
            if section.junction:
                continue
            arrive = index
            ahead = next((j for j in range(k + 1, len(sections)) if sections[j].junction), None)
            if ahead is None or ahead != k + 1:
                out[k] = _lane_line(section, arrive, arrive)
                continue
            ways = sections[ahead].connections
            way = min(ways, key=lambda w: (abs(w.from_index - arrive), w.from_index))
            out[k], out[ahead] = _lane_line(section, arrive, way.from_index), way
            index = way.to_index
        return out

    def speed_limits(self, curve_accel: float = CURVE_ACCEL, brake: float = BRAKE) -> np.ndarray:
        """[m/s] at each point: the bends' speeds — the lateral acceleration ``curve_accel``,
        and the rate at which the car's steering can change its path's curvature
        (``curvature_rate``: a bend's curvature must be reached in its own entry) —
        reached from behind at ``brake``."""
        if self._limits is None:
            # the heading's change over +-SPAN: a bend's mean curvature, not the spikes a polyline's corners give
            s = self.path.s
            heading = np.unwrap(self.path.yaw(s))
            kappa = np.abs(np.interp(s + SPAN, s, heading) - np.interp(s - SPAN, s, heading)) / (2.0 * SPAN)
            entry = np.abs(np.interp(s + ENTRY, s, kappa) - np.interp(s - ENTRY, s, kappa)) / (2.0 * ENTRY)
            limit = np.minimum(np.sqrt(curve_accel / np.maximum(kappa, 1e-9)),
                               self.curvature_rate / np.maximum(entry, 1e-9))
            gaps = np.diff(self.path.s)
            for k in range(len(limit) - 2, -1, -1):
                limit[k] = min(limit[k], math.sqrt(limit[k + 1] ** 2 + 2.0 * brake * gaps[k]))
            self._limits = limit
        return self._limits

    def speed_at(self, s: float, ahead: float = 0.0) -> float:
        """[m/s] the speed the path allows from frame arc length ``s`` to ``ahead`` metres on."""
        limits = self.speed_limits()
        if ahead <= 0.0:
            return float(np.interp(s, self.along, limits))
        return float(np.min(np.interp(np.linspace(s, s + ahead, 8), self.along, limits)))


@dataclass(frozen=True)
class LaneChange:
    """Where the lane path moves to a lane that leads on: from Y ``before`` to ``after``."""

    begin: float  # [m] frame arc length
    end: float
    before: float  # [m] Y
    after: float


class _LaneLine:
    """Y over s on an edge: the ``arrive`` lane's centre, changed to the ``leave`` lane's along
    a raised cosine over the last stretch before the edge's end."""

    def __init__(self, section: RoadSection, arrive: int, leave: int) -> None:
        centres = section.lane_centres
        self.y0, self.y1 = centres[min(arrive, len(centres) - 1)], centres[min(leave, len(centres) - 1)]
        self.change = None
        if self.y0 != self.y1:
            length = change_length(section)
            begin = section.s1 - 5.0 - length
            self.change = LaneChange(begin, begin + length, self.y0, self.y1)

    def __call__(self, s) -> np.ndarray:
        s = np.atleast_1d(s)
        if self.change is None:
            return np.full(len(s), self.y0)
        u = np.clip((s - self.change.begin) / (self.change.end - self.change.begin), 0.0, 1.0)
        return self.y0 + (self.y1 - self.y0) * 0.5 * (1.0 - np.cos(math.pi * u))


_lane_line = _LaneLine


def change_length(section: RoadSection) -> float:
    """[m] the lane path's change to a lane that leads on, on ``section``: up to ``CHANGE``
    metres, ending 5 m before the edge does."""
    return min(CHANGE, max(section.s1 - section.s0 - 10.0, 5.0))


def stop_speed(distance: float, brake: float = BRAKE) -> float:
    """[m/s] the speed from which the car stops within ``distance`` metres at ``brake``."""
    return math.sqrt(2.0 * brake * max(distance, 0.0))


def signal_says_stop(state: str, distance: float, speed: float, brake: float = BRAKE) -> bool:
    """As SUMO's drivers: stop at red; at yellow when the stop line can still be reached
    braking at ``brake``; go at green."""
    if state in "rRu":
        return True
    if state in "yY":
        return speed * speed / (2.0 * brake) <= distance
    return False


__all__ = ["Connection", "LaneChange", "LanePlan", "Route", "StopLine", "signal_says_stop", "stop_speed"]
