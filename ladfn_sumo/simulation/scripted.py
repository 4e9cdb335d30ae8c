"""A scripted ego: along a fixed lateral line of the route frame, from rest to a constant
speed (constant acceleration over ``ramp`` seconds), then at that speed.

Used where the ego's path must not depend on any estimate: the sensor preview, the
benchmarks and the odometry calibration. Starting from rest matters for odometry: a
LIDAR odometry started at speed has no motion prior for its first sweeps, as no real
car does either.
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
    speed: float  # [m/s] after the ramp
    ramp: float = 0.0  # [s] from rest to ``speed``; 0: at speed from the start

    def travelled(self, t: float) -> float:
        """Distance [m] driven t seconds after the start."""
        if t < self.ramp:
            return 0.5 * self.speed * t * t / self.ramp
        return self.speed * (t - 0.5 * self.ramp)

    def pose(self, t: float) -> tuple[float, float, float]:
        """(x, y, yaw) of the ego's box centre at time t [s] after the start."""
        s = self.s0 + self.travelled(t)
        x, y = self.frame.to_world(np.array([[s, self.lateral]]))[0]
        return float(x), float(y), float(self.frame.heading(s)[0])
