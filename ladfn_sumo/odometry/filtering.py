"""The paper's "+F": drop the points of vehicles before odometry and features, using the
simulator's ground-truth labels as the paper used CARLA's semantic LIDAR. Vehicles were
still there when the sweep was cast, so they still occlude what lies behind them."""

from __future__ import annotations

from ladfn_sumo.sensor.lidar import Scan
from ladfn_sumo.world.labels import Label


def drop_vehicles(scan: Scan) -> Scan:
    return scan.select(scan.label != Label.VEHICLE)
