"""A 2-D cubic spline parameterised by arc length, the interface Stanley needs
(PythonRobotics' ``CubicSpline2D``: position, yaw and curvature at s), on scipy."""

from __future__ import annotations

import numpy as np
from scipy.interpolate import CubicSpline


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
