"""One odometry interface, two backends chosen by config (``backend``) or ``--odometry``.

``register(points, times) -> 4x4``: the sensor's pose at the end of the sweep in the
odometry frame, whose identity is the first sweep's pose. ``points`` are in the sensor
frame of their firing instants, ``times`` their fractions of the sweep in [0, 1).
"""

from __future__ import annotations

from typing import Literal, Protocol

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from ladfn_sumo.odometry.kiss import KissOdometry, KissSettings
from ladfn_sumo.odometry.loam import LoamOdometry, LoamSettings
from ladfn_sumo.sensor.lidar import LidarConfig


class Odometry(Protocol):
    def register(self, points: np.ndarray, times: np.ndarray, rings: np.ndarray | None = None,
                 found=None) -> np.ndarray: ...


class OdometryConfig(BaseModel):
    model_config = ConfigDict(extra="forbid")

    backend: Literal["kiss", "loam"] = "loam"  # the default by calibration (README)
    threads: int = Field(0, ge=0)  # for the loam backend's pairing; 0: every core (the result is the same)
    kiss: KissSettings = KissSettings()
    loam: LoamSettings = LoamSettings()


def make_odometry(config: OdometryConfig, lidar: LidarConfig) -> Odometry:
    if config.backend == "kiss":
        return KissOdometry(config.kiss, lidar.range, lidar.min_range)
    return LoamOdometry(config.loam, lidar, config.threads)
