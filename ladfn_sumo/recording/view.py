"""A run as a Rerun recording (``run.rrd``; open it with ``rerun DIR/run.rrd``), on the
timeline ``sim`` [s]:

- ``world/sweep``: the sweep placed by the *estimated* pose, coloured by label (vehicles red);
- ``world/map``: what the odometry's estimate has built so far (0.5 m voxels), every second;
- ``world/truth``, ``world/estimate``: the LIDAR's true and estimated paths so far;
- ``world/ego``, ``world/traffic``: the true ego box and every other vehicle's;
- ``world/plan``: the path being tracked (the lane, or the planner's spline through its waypoints).

Needs ``rerun-sdk`` (``pip install 'ladfn_sumo[view]'``).
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from ladfn_sumo.geometry import transform_points
from ladfn_sumo.world.labels import Label

COLOURS = {Label.NONE: (128, 128, 128), Label.GROUND: (150, 120, 90), Label.ROAD: (90, 90, 90),
           Label.SIDEWALK: (170, 170, 170), Label.BUILDING: (70, 130, 220), Label.VEGETATION: (60, 170, 60),
           Label.POLE: (230, 200, 40), Label.VEHICLE: (230, 40, 40)}
PALETTE = np.array([COLOURS.get(Label(k), (255, 255, 255)) if k in Label._value2member_map_ else (255, 255, 255)
                    for k in range(256)], dtype=np.uint8)
MAP_VOXEL = 0.5  # [m]
MAP_EVERY = 10  # sweeps between two logs of the map


def available() -> bool:
    try:
        import rerun  # noqa: F401
    except ImportError:
        return False
    return True


class RunView:
    def __init__(self, path: Path, name: str) -> None:
        import rerun as rr

        self.rr = rr
        app = "ladfn_sumo-" + re.sub(r"[^A-Za-z0-9_-]", "-", name)  # Rerun's entry names: no "/" or "."
        self.stream = rr.RecordingStream(app, recording_id=name)
        self.stream.save(str(path))
        self.stream.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
        self.truth: list[np.ndarray] = []
        self.estimate: list[np.ndarray] = []
        self.map = np.zeros((0, 3))  # one point a MAP_VOXEL voxel
        self.pending: list[np.ndarray] = []  # static points since the map was last logged
        self.count = 0

    def add(self, t: float, tick, estimated_sensor: np.ndarray | None, path_xy: np.ndarray | None) -> None:
        rr, log = self.rr, self.stream.log
        self.stream.set_time("sim", duration=float(t))
        self.truth.append(tick.sensor[:3, 3].copy())
        log("world/truth", rr.LineStrips3D([np.array(self.truth)], colors=[(40, 200, 40)]))
        if estimated_sensor is not None:
            self.estimate.append(estimated_sensor[:3, 3].copy())
            log("world/estimate", rr.LineStrips3D([np.array(self.estimate)], colors=[(230, 120, 30)]))
            points = transform_points(estimated_sensor, tick.scan.points)
            log("world/sweep", rr.Points3D(points, colors=PALETTE[tick.scan.label], radii=0.05))
            self.pending.append(points[tick.scan.label != Label.VEHICLE])
            if self.count % MAP_EVERY == 0:  # the first point seen in a voxel stays
                merged = np.vstack([self.map, *self.pending])
                _, first = np.unique(np.floor(merged / MAP_VOXEL).astype(np.int64), axis=0, return_index=True)
                self.map, self.pending = merged[np.sort(first)], []
                log("world/map", rr.Points3D(self.map, colors=[(200, 200, 200)], radii=0.04))
        boxes = tick.traffic
        if boxes:
            log("world/traffic", rr.Boxes3D(
                centers=[(b.x, b.y, 0.5 * b.height) for b in boxes],
                half_sizes=[(0.5 * b.length, 0.5 * b.width, 0.5 * b.height) for b in boxes],
                rotation_axis_angles=[rr.RotationAxisAngle(axis=(0, 0, 1), radians=b.yaw) for b in boxes],
                labels=[b.id for b in boxes], colors=[(230, 40, 40)]))
        else:
            log("world/traffic", rr.Clear(recursive=False))
        if path_xy is not None and len(path_xy):
            log("world/plan", rr.LineStrips3D([np.column_stack([path_xy, np.full(len(path_xy), 0.2)])],
                                              colors=[(40, 160, 230)]))
        self.count += 1

    def ego(self, x: float, y: float, yaw: float, size: tuple[float, float, float]) -> None:
        rr = self.rr
        self.stream.log("world/ego", rr.Boxes3D(centers=[(x, y, 0.5 * size[2])],
                                               half_sizes=[(0.5 * size[0], 0.5 * size[1], 0.5 * size[2])],
                                               rotation_axis_angles=[rr.RotationAxisAngle(axis=(0, 0, 1), radians=yaw)],
                                               colors=[(40, 200, 40)]))

    def close(self) -> None:
        self.stream.flush()
        self.stream.disconnect()
