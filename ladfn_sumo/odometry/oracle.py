"""The ``oracle`` backend: the sensor's true pose, as a lower bound of drift.

Everything else in the loop stays as it is (the LIDAR is cast, features and y_c are
computed from the sweep, the controllers drive on the "estimate"); only the registration
is replaced by the truth, handed in by the loop as a callable that returns the true
sensor pose in the odometry frame (identity at the first sweep). It makes closed-loop
studies of the planner fast (no registration) and drift-free by construction.
"""

from __future__ import annotations

from typing import Callable

import numpy as np


class OracleOdometry:
    def __init__(self, truth: Callable[[], np.ndarray]) -> None:
        self._truth = truth

    def register(self, points: np.ndarray, times: np.ndarray, rings: np.ndarray | None = None,
                 found=None, imu=None, wheels=None) -> np.ndarray:
        return np.array(self._truth(), dtype=float)
