"""A scripted ego: along a fixed lateral line of the route frame, from rest to a constant
speed (constant acceleration over ``ramp`` seconds), then at that speed; optionally with
lane changes at fixed places (a raised-cosine shift of the line, heading along it).

Used where the ego's path must not depend on any estimate: the sensor preview, the
benchmarks and the odometry calibration. Starting from rest matters for odometry: a
LIDAR odometry started at speed has no motion prior for its first sweeps, as no real
car does either.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ladfn_sumo.simulation.network import RouteFrame


@dataclass(frozen=True)
class ScriptedEgo:
    frame: RouteFrame
    s0: float  # [m] start along the route
    lateral: float  # [m] Y held throughout (left positive)
    speed: float  # [m/s] after the ramp
    ramp: float = 0.0  # [s] from rest to ``speed``; 0: at speed from the start
    # lane changes: (where [m driven], by [m, left positive], over [m]) - Y moves by ``by`` along a
    # raised cosine over ``over`` metres starting ``where`` metres after the start (slope <= by * pi / 2 / over)
    shifts: tuple[tuple[float, float, float], ...] = ()

    def travelled(self, t: float) -> float:
        """Distance [m] driven t seconds after the start."""
        if t < self.ramp:
            return 0.5 * self.speed * t * t / self.ramp
        return self.speed * (t - 0.5 * self.ramp)

    def speed_at(self, t: float) -> float:
        """[m/s] t seconds after the start."""
        return self.speed * min(t / self.ramp, 1.0) if self.ramp > 0 else self.speed

    def pose(self, t: float) -> tuple[float, float, float]:
        """(x, y, yaw) of the ego's box centre at time t [s] after the start."""
        driven = self.travelled(t)
        s = self.s0 + driven
        lateral, slope = self.offset(driven)
        x, y = self.frame.to_world(np.array([[s, lateral]]))[0]
        return float(x), float(y), self.heading(s) + math.atan(slope)

    def heading(self, s: float) -> float:
        """The centre line's yaw [rad] at s, linear in s between its segments' middles: a bend
        drawn as a polyline turns the car at the bend's rate, not by a segment's angle at each
        vertex (a straight line's yaw is its own)."""
        middles, yaw = self._segments
        return float(np.interp(s, middles, yaw))

    @cached_property
    def _segments(self) -> tuple[np.ndarray, np.ndarray]:
        """The centre line's segments: their middles' arc length [m] and yaw [rad, unwrapped]."""
        line = self.frame.line
        return line.s[:-1] + 0.5 * line.seg_len, np.unwrap(np.arctan2(line.seg_dir[:, 1], line.seg_dir[:, 0]))

    def offset(self, driven: float) -> tuple[float, float]:
        """Y [m] and dY/ds after ``driven`` metres (the lane changes' raised cosines)."""
        lateral, slope = self.lateral, 0.0
        for where, by, over in self.shifts:
            u = min(max((driven - where) / over, 0.0), 1.0)
            lateral += 0.5 * by * (1.0 - math.cos(math.pi * u))
            slope += 0.5 * by * math.pi / over * math.sin(math.pi * u) if 0.0 < u < 1.0 else 0.0
        return lateral, slope
