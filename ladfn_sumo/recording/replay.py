"""Replay: a recording's sweeps (and IMU samples and wheel speeds) registered by any of this
project's estimators, so a recording made once is the identical input for each of them."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ladfn_sumo.odometry.base import OdometryConfig, estimator_settings, make_odometry
from ladfn_sumo.recording.writer import load_recording
from ladfn_sumo.sensor.imu import ImuSamples
from ladfn_sumo.sensor.lidar import LidarConfig
from ladfn_sumo.sensor.wheels import WheelSpeeds
from ladfn_sumo.world.labels import Label

SLACK = 1e-4  # [s] a sample belongs to the sweep that ends at or just after it (the file's rounding)


def imu_by_sweep(folder: Path, times: np.ndarray, extrinsic) -> list[ImuSamples | None]:
    """The recording's IMU samples split as the loop delivered them: those up to each sweep's
    end since the last (the first sweep's with the standstill pre-roll)."""
    path = Path(folder) / "imu.csv"
    if not path.is_file() or extrinsic is None:
        return [None] * len(times)
    rows = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    owner = np.searchsorted(times + SLACK, rows[:, 0], side="left")
    extrinsic = np.asarray(extrinsic)
    return [ImuSamples(r[:, 0], r[:, 1:4], r[:, 4:7], r[:, 7] > 0.5, extrinsic)
            for r in (rows[owner == k] for k in range(len(times)))]


def wheels_by_sweep(folder: Path, times: np.ndarray, geometry: dict | None) -> list[WheelSpeeds | None]:
    """The recording's wheel-speed reports split as the loop delivered them (none: a recording
    made without the wheel-speed sensors, or before they carried the axle's position)."""
    path = Path(folder) / "wheels.csv"
    if not path.is_file() or not geometry or "axle_m" not in geometry:
        return [None] * len(times)
    rows = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    owner = np.searchsorted(times + SLACK, rows[:, 0], side="left")
    axle = tuple(float(v) for v in geometry["axle_m"])
    teeth = int(geometry.get("teeth", WheelSpeeds.teeth))  # recordings before it was written: the sensor's default
    return [WheelSpeeds(r[:, 0], r[:, 1:3], float(geometry["track_m"]), float(geometry["radius_m"]), axle, teeth)
            for r in (rows[owner == k] for k in range(len(times)))]


def replay(folder: Path, estimator: str, drop_vehicles: bool = False, threads: int = 0):
    """``estimator`` (a name of ``odometry.base.ESTIMATORS``) over the recording in ``folder``;
    ``drop_vehicles``: "+F", the points labelled vehicle dropped. Returns the sweeps' times,
    the estimated and the true sensor poses (the first sweep's frame)."""
    meta, sweeps, truth = load_recording(folder)
    times = np.loadtxt(Path(folder) / "times.txt", ndmin=1)
    lidar = LidarConfig(**meta["lidar"])
    config = OdometryConfig(**estimator_settings(estimator, threads))
    current = {"k": 0}
    odometry = make_odometry(config, lidar, truth=lambda: truth[current["k"]])
    samples = imu_by_sweep(folder, times, meta.get("imu_in_lidar"))
    wheels = wheels_by_sweep(folder, times, meta.get("wheels"))
    poses = []
    for k, sweep in enumerate(sweeps):
        current["k"] = k
        keep = sweep.label != Label.VEHICLE if drop_vehicles else slice(None)
        poses.append(odometry.register(sweep.points[keep], sweep.time[keep], sweep.ring[keep], imu=samples[k],
                                     wheels=wheels[k]))
    return times, np.array(poses), truth
