"""A 2-D cubic spline parameterised by arc length, the interface Stanley needs
(PythonRobotics' ``CubicSpline2D``: position, yaw and curvature at s), on scipy, and the
step that makes the planner's waypoints followable before a spline goes through them."""

from __future__ import annotations

import numpy as np
from scipy.interpolate import CubicSpline, make_smoothing_spline


class ArcSpline:
    """x(s), y(s) through the waypoints, s the cumulative chord length (~ arc length)."""

    def __init__(self, points: np.ndarray) -> None:
        points = np.asarray(points, dtype=float)
        keep = np.r_[True, np.linalg.norm(np.diff(points, axis=0), axis=1) > 1e-3]
        points = points[keep]
        if len(points) < 2:
            raise ValueError("a spline needs at least two distinct waypoints")
        self.s = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(points, axis=0), axis=1))]
        bc = "natural" if len(points) > 2 else "not-a-knot"
        self._x = CubicSpline(self.s, points[:, 0], bc_type=bc)
        self._y = CubicSpline(self.s, points[:, 1], bc_type=bc)

    @property
    def length(self) -> float:
        return float(self.s[-1])

    def position(self, s) -> np.ndarray:
        s = np.clip(s, 0.0, self.length)
        return np.stack([self._x(s), self._y(s)], axis=-1)

    def yaw(self, s) -> np.ndarray:
        s = np.clip(s, 0.0, self.length)
        return np.arctan2(self._y(s, 1), self._x(s, 1))

    def curvature(self, s) -> np.ndarray:
        s = np.clip(s, 0.0, self.length)
        dx, dy, ddx, ddy = self._x(s, 1), self._y(s, 1), self._x(s, 2), self._y(s, 2)
        return (dx * ddy - dy * ddx) / np.power(dx * dx + dy * dy, 1.5)


def trackable_waypoints(waypoints: np.ndarray, smoothing: float, max_slope: float) -> np.ndarray:
    """The planner's waypoints (X forward, Y lateral, the ego's first) made followable by a
    car: Y smoothed over X by a penalised cubic smoothing spline (scipy's
    ``make_smoothing_spline``, ``lam = smoothing``; 0 keeps Y as planned) pinned at the
    ego, then rate-limited to ``max_slope`` metres sideways per metre forward.

    The abstraction the policy was trained on lets the ego jump 2 m sideways in 1 m
    forward and, near traffic, where its reward has no cost for lateral motion, the policy
    zig-zags; tracked literally that swings a car's heading by tens of degrees a second.
    """
    points = np.array(waypoints, dtype=float)
    x, y = points[:, 0], points[:, 1]
    if smoothing > 0.0 and len(points) >= 5 and np.all(np.diff(x) > 0.0):
        weights = np.ones(len(x))
        weights[0] = 1e3  # the path starts where the ego is
        y = make_smoothing_spline(x, y, w=weights, lam=smoothing)(x)
        y[0] = points[0, 1]
    limited = y.copy()
    for k in range(1, len(x)):
        step = max_slope * abs(x[k] - x[k - 1])
        limited[k] = limited[k - 1] + np.clip(y[k] - limited[k - 1], -step, step)
    return np.column_stack([x, limited])
