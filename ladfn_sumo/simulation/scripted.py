"""A scripted ego: a car rolling along a fixed lateral line of the route frame, from rest to
a constant speed (constant acceleration over ``ramp`` seconds), then at that speed;
optionally with lane changes at fixed places (a raised-cosine shift of the line).

It rolls as a kinematic bicycle does: the rear axle's centre moves along the line with the
car's heading (no side slip at the rear wheels), and the box centre, half the wheelbase
ahead, moves at the slip angle ``atan(curvature * wheelbase / 2)`` from it — the same
geometry as ``control.vehicle``'s bicycle, so the wheel-speed sensor and the IMU read what a
rolling car gives them, not a box slid along the line. The rear axle's path is the line's
heading integrated along its length (a table every ``STEP``), so it rolls exactly; a bend
drawn as a polyline turns the car at the bend's rate, not by a segment's angle at each
vertex: the heading changes linearly over half the shorter of the two segments either side
of each vertex (over a uniformly drawn arc: at a constant rate).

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

STEP = 0.05  # [m] the rear axle's path table (its position error from the trapezoid: well below a micrometre a metre)


@dataclass(frozen=True)
class ScriptedEgo:
    frame: RouteFrame
    s0: float  # [m] the box centre's start along the route (the rear axle starts half the wheelbase behind)
    lateral: float  # [m] Y of the rear axle's line (left positive)
    speed: float  # [m/s] the rear axle's after the ramp
    ramp: float = 0.0  # [s] from rest to ``speed``; 0: at speed from the start
    # lane changes: (where [m], by [m, left positive], over [m]) - the line's Y moves by ``by`` along a raised
    # cosine over ``over`` metres of the route starting ``where`` metres past s0 (slope <= by * pi / 2 / over)
    shifts: tuple[tuple[float, float, float], ...] = ()
    wheelbase: float = 2.7  # [m] (body.wheelbase's car)

    def travelled(self, t: float) -> float:
        """Distance [m] the rear axle has rolled t seconds after the start."""
        if t < self.ramp:
            return 0.5 * self.speed * t * t / self.ramp
        return self.speed * (t - 0.5 * self.ramp)

    def speed_at(self, t: float) -> float:
        """The rear axle's speed [m/s] t seconds after the start."""
        return self.speed * min(t / self.ramp, 1.0) if self.ramp > 0 else self.speed

    def pose(self, t: float) -> tuple[float, float, float]:
        """(x, y, yaw) of the ego's box centre at time t [s] after the start."""
        sigma, table = self.travelled(t), self._path
        x, y, yaw = (float(np.interp(sigma, table[0], column)) for column in table[1:4])
        half = 0.5 * self.wheelbase
        return x + half * math.cos(yaw), y + half * math.sin(yaw), yaw

    def curvature(self, t: float) -> float:
        """The rear axle's path curvature [rad/m] (its heading's change per metre rolled) at time t."""
        sigma, table = self.travelled(t), self._path
        return float(np.interp(sigma, table[0], table[4]))

    def slip(self, t: float) -> float:
        """The box centre's velocity angle from the heading [rad] (the bicycle's beta)."""
        return math.atan(0.5 * self.wheelbase * self.curvature(t))

    def box_speed(self, t: float) -> float:
        """The box centre's speed [m/s]: the rear axle's over cos(slip)."""
        return self.speed_at(t) * math.hypot(1.0, 0.5 * self.wheelbase * self.curvature(t))

    def heading(self, s: float | np.ndarray) -> np.ndarray | float:
        """The centre line's yaw [rad] at s: each segment's own, changing linearly over half the
        shorter segment either side of each vertex (a straight line's yaw is its own)."""
        knots, yaw = self._knots
        return np.interp(s, knots, yaw) if np.ndim(s) else float(np.interp(s, knots, yaw))

    @cached_property
    def _knots(self) -> tuple[np.ndarray, np.ndarray]:
        """The heading's knots: arc length [m] and yaw [rad, unwrapped], two at each vertex."""
        line = self.frame.line
        yaw = np.unwrap(np.arctan2(line.seg_dir[:, 1], line.seg_dir[:, 0]))
        half = 0.5 * np.minimum(line.seg_len[:-1], line.seg_len[1:])  # at each inner vertex
        vertices = line.s[1:-1]
        knots = np.column_stack([vertices - half, vertices + half]).ravel()
        values = np.column_stack([yaw[:-1], yaw[1:]]).ravel()
        if not len(knots):
            return np.array([0.0]), yaw[:1]
        return np.maximum.accumulate(knots), values  # abutting windows may cross by a rounding

    def offset(self, driven: float) -> tuple[float, float]:
        """Y [m] and dY/ds ``driven`` metres of the route past s0 (the lane changes' raised cosines)."""
        lateral, slope = self.lateral, 0.0
        for where, by, over in self.shifts:
            u = min(max((driven - where) / over, 0.0), 1.0)
            lateral += 0.5 * by * (1.0 - math.cos(math.pi * u))
            slope += 0.5 * by * math.pi / over * math.sin(math.pi * u) if 0.0 < u < 1.0 else 0.0
        return lateral, slope

    @cached_property
    def _path(self) -> np.ndarray:
        """The rear axle's path, (5, n): distance rolled [m], x, y [m], heading [rad] and
        curvature [rad/m], every ``STEP`` of the route from the start to 50 m past the route's end:
        the line's heading plus the lane changes' slope (on a bend at Y the road's length is
        (1 - curvature Y) of the centre line's), integrated."""
        start = self.s0 - 0.5 * self.wheelbase
        s = start + STEP * np.arange(int(math.ceil((self.frame.length + 50.0 - start) / STEP)) + 1)
        line_yaw = self.heading(s)
        bend = np.gradient(line_yaw, s)
        lateral, slope = np.array([self.offset(v - self.s0) for v in s]).T
        scale = 1.0 - bend * lateral  # the road's length at Y per metre of the centre line
        yaw = line_yaw + np.arctan2(slope, scale)
        rate = np.hypot(scale, slope)  # metres rolled per metre of s
        step = 0.5 * (rate[1:] + rate[:-1]) * STEP
        sigma = np.r_[0.0, np.cumsum(step)]
        x0, y0 = self.frame.to_world(np.array([[start, lateral[0]]]))[0]
        x = x0 + np.r_[0.0, np.cumsum(step * np.cos(0.5 * (yaw[1:] + yaw[:-1])))]
        y = y0 + np.r_[0.0, np.cumsum(step * np.sin(0.5 * (yaw[1:] + yaw[:-1])))]
        return np.vstack([sigma, x, y, yaw, np.gradient(yaw, sigma)])
