"""A scripted ego: constant speed along a fixed lateral line of the route frame.

Used where the ego's path must not depend on any estimate: the sensor preview, the
benchmarks and the odometry calibration.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ladfn_sumo.simulation.network import RouteFrame


@dataclass(frozen=True)
class ScriptedEgo:
    frame: RouteFrame
    s0: float  # [m] start along the route
    lateral: float  # [m] Y held throughout (left positive)
    speed: float  # [m/s]

    def pose(self, t: float) -> tuple[float, float, float]:
        """(x, y, yaw) of the ego's box centre at time t [s] after the start."""
        s = self.s0 + self.speed * t
        x, y = self.frame.to_world(np.array([[s, self.lateral]]))[0]
        return float(x), float(y), float(self.frame.heading(s)[0])
