"""One odometry interface, three backends chosen by config (``backend``) or ``--odometry``:
``loam`` (the default by calibration), ``kiss`` (KISS-ICP, for comparison) and ``oracle``
(the true pose, the lower bound of drift; the loop hands it the truth).

``register(points, times) -> 4x4``: the sensor's pose at the end of the sweep in the
odometry frame, whose identity is the first sweep's pose. ``points`` are in the sensor
frame of their firing instants, ``times`` their fractions of the sweep in [0, 1).
"""

from __future__ import annotations

from typing import Callable, Literal, Protocol

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, field_validator

from ladfn_sumo.odometry.kiss import KissOdometry, KissSettings
from ladfn_sumo.odometry.loam import LoamOdometry, LoamSettings
from ladfn_sumo.odometry.names import ESTIMATORS, JUDGES, estimator_settings  # noqa: F401 - re-exported
from ladfn_sumo.odometry.oracle import OracleOdometry
from ladfn_sumo.sensor.lidar import LidarConfig


class Odometry(Protocol):
    def register(self, points: np.ndarray, times: np.ndarray, rings: np.ndarray | None = None,
                 found=None, imu=None, wheels=None) -> np.ndarray: ...


class OdometryConfig(BaseModel):
    model_config = ConfigDict(extra="forbid")

    backend: Literal["kiss", "loam", "oracle"] = "loam"  # the default by calibration (docs/odometry.md)
    threads: int = Field(0, ge=0)  # for the loam backend's pairing; 0: every core (the result is the same)
    kiss: KissSettings = KissSettings()
    loam: LoamSettings = LoamSettings()
    # estimators (by name) that register exactly the sweeps the driving one gets (+F: the filtered ones), each
    # into its own trajectory and drift metrics, and never steer: a drive judged by estimators in other regimes
    judges: list[Literal[JUDGES]] = []  # type: ignore[valid-type]

    @field_validator("judges")
    @classmethod
    def _once_each(cls, value: list[str]) -> list[str]:
        if len(set(value)) != len(value):
            raise ValueError("name each judge once")
        return value


def judge_config(config: OdometryConfig, name: str) -> OdometryConfig:
    """The configuration of judge ``name``: the run's own estimator settings (its ``kiss`` and
    ``loam`` sections) with the judge's overrides on top, and no judges of its own."""
    own = estimator_settings(name, config.threads)
    data = config.model_dump()
    data.update(backend=own["backend"], loam={**data["loam"], **own.get("loam", {})}, judges=[])
    return OdometryConfig(**data)


def make_judges(config: OdometryConfig, lidar: LidarConfig) -> dict[str, Odometry | None]:
    """One estimator a judge, each its own state: what it registers never reaches the drive.
    None for a judge configured as the driving estimator is (a sweep judged by every estimator
    has one drive by each): its trajectory is the drive's own, registered once."""
    driver = config.model_copy(update={"judges": []})
    judges = {name: judge_config(config, name) for name in config.judges}
    return {name: None if judged == driver else make_odometry(judged, lidar) for name, judged in judges.items()}


def make_odometry(config: OdometryConfig, lidar: LidarConfig,
                  truth: Callable[[], np.ndarray] | None = None) -> Odometry:
    """The configured backend; ``truth`` (the true sensor pose in the odometry frame, now)
    is what the ``oracle`` returns, and only it reads it."""
    if config.backend == "oracle":
        if truth is None:
            raise ValueError("the oracle odometry needs the truth")
        return OracleOdometry(truth)
    if config.backend == "kiss":
        return KissOdometry(config.kiss, lidar.range, lidar.min_range)
    return LoamOdometry(config.loam, lidar, config.threads)
