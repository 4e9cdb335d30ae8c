"""The estimators by name, one name everywhere (the CLI, the tools, results.csv, the
summaries, the docs), as the overrides of ``OdometryConfig`` that make each. Plain data, so
that a command line can offer the names before the estimators' compiled code loads."""

from __future__ import annotations

import copy

# "loam" is the default: the registration, the car's IMU and its wheel speeds in one factor graph;
# "loam-lidar" the paper's LIDAR-only LOAM.
ESTIMATORS = {
    "loam": {"backend": "loam", "loam": {"imu": "graph"}},
    "loam-lidar": {"backend": "loam", "loam": {"imu": "off"}},
    "kiss": {"backend": "kiss"},
    "oracle": {"backend": "oracle"},  # the true pose: what the planner and the car do, drift aside
}


def estimator_settings(name: str, threads: int = 0, loam: dict | None = None) -> dict:
    """The OdometryConfig fields of estimator ``name`` (``ESTIMATORS``), with ``threads`` and
    further ``loam`` settings on top."""
    settings = {**copy.deepcopy(ESTIMATORS[name]), "threads": threads}  # the caller's own: ESTIMATORS stays
    if loam:
        settings["loam"] = {**settings.get("loam", {}), **loam}
    return settings


# estimators that may judge a drive (odometry.judges): every one but the truth
JUDGES = tuple(name for name in ESTIMATORS if name != "oracle")
