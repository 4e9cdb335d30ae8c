"""A run's sweeps, inertial samples and true sensor poses, written as the field's tools read them.

``DIR/`` (written into a hidden staging folder beside it, moved into place whole at the end;
a run that fails or is interrupted leaves none of it):

- ``sweeps/NNNNNN.ply``: a sweep as the LIDAR delivered it, before "+F" (binary PLY:
  ``x y z`` [m] in the sensor frame of each point's firing instant, ``time`` [s] from the
  sweep's start, ``ring`` 0 = the lowest beam, ``label`` the world's class, 7 = vehicle;
  drop those to replay "+F"). KISS-ICP's generic loader reads the folder, the per-point
  times with it: ``kiss_icp_pipeline DIR/sweeps``.
- ``velodyne/NNNNNN.bin``, ``poses.txt``, ``times.txt``: the KITTI odometry layout
  (float32 ``x y z intensity`` a point, intensity 0: the simulated LIDAR has none; a line a
  sweep of the sensor's true pose at the sweep's end in the first sweep's frame, 3x4
  row-major — KITTI's convention with the LIDAR as the reference sensor; the sweeps' end
  times [s] on the run's clock, 0 at the start: ``gt.tum``'s and the IMU's). ``evo_traj kitti DIR/poses.txt`` reads it.
- ``gt.tum``: the same poses as TUM lines (time, position, quaternion x y z w).
- ``imu.csv`` (with the IMU on): time [s], angular rate x y z [rad/s], specific force x y z
  [m/s^2] in the IMU's axes, ``rest`` (the car stood still), the standstill pre-roll first.
- ``wheels.csv`` (with the wheel-speed sensors on): time [s], the rear left and right wheels'
  speeds [m/s] as the car reports them (its nominal radius times the measured wheel rate;
  ``meta.json``'s ``wheels`` has that radius and the track).
- ``bag/``: a ROS 2 bag of the same (``recording.bag``: the sweeps as PointCloud2 with ring
  and time, the IMU as Imu, the wheel rates as JointState, the truth as Odometry, the IMU's
  mount on /tf_static).
- ``run.rrd`` (with ``rerun-sdk`` installed: ``pip install 'ladfn_sumo[view]'``): the run to
  watch in the Rerun viewer (``recording.view``).
- ``kiss_icp.yaml``: this project's ``kiss`` settings as KISS-ICP's own configuration:
  ``kiss_icp_pipeline --config DIR/kiss_icp.yaml DIR/sweeps`` replays the ``kiss`` backend.
- ``meta.json``: the scene, seed, sensor settings, the IMU's pose in the LIDAR frame, the
  first sweep's world pose (the recording's frame in the world) and the label names.
"""

from __future__ import annotations

import json
import os
import shutil
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ladfn_sumo.errors import OutputError, held_signals

with held_signals():  # errors.held_signals: its initialisation must not be cut
    import open3d as o3d
from ladfn_sumo.geometry import invert
from ladfn_sumo.sensor.lidar import LidarConfig
from ladfn_sumo.tum import tum_text
from ladfn_sumo.world.labels import Label

BYTES_A_POINT = 3 * 8 + 8 + 1 + 1 + 16 + 24 + 10  # the PLY's fields, the KITTI bin's, the bag's, headroom


def estimate_size(lidar: LidarConfig, seconds: float, hit_share: float = 0.8) -> float:
    """A recording's size [MB] for ``seconds`` of driving: every ray a sweep, ``hit_share`` of them returning."""
    sweeps = seconds * lidar.rate
    return sweeps * lidar.channels * lidar.columns * hit_share * BYTES_A_POINT / 1e6


def expected_seconds(run_length: float | None, cruise_speed: float) -> float:
    """How long a run of ``run_length`` metres (300 if not given) lasts at ``cruise_speed``, plus the start [s]."""
    return (run_length or 300.0) / max(cruise_speed, 1.0) + 5.0


def check_record(out: Path) -> None:
    """A recording goes into a new (or an empty) folder that can be written: an OutputError otherwise."""
    out = Path(out)
    if out.exists() and (not out.is_dir() or any(out.iterdir())):
        raise OutputError(f"--record {out}: exists and is not an empty folder; give a new one")
    check_record_root(out.parent, out)


def check_record_root(root: Path, named: Path | None = None) -> None:
    """Recordings can be made under ``root`` (it, or its nearest existing parent, is a folder
    that can be written): an OutputError naming ``--record named`` otherwise."""
    out, base = Path(named or root), Path(root)
    while not base.exists():
        base = base.parent
    if not base.is_dir():
        raise OutputError(f"--record {out}: {base} is a file; give a folder path")
    if not os.access(base, os.W_OK | os.X_OK):
        raise OutputError(f"--record {out}: {base} cannot be written; give a folder you may write")


class Recording:
    """Collects a run's ticks into ``out`` (see the module's doc)."""

    def __init__(self, out: Path, lidar: LidarConfig, meta: dict, kiss=None) -> None:
        """``kiss``: a ``kiss_icp.config.KISSConfig`` to write as ``kiss_icp.yaml`` (None: none)."""
        self.out = Path(out)
        check_record(self.out)
        self.out.parent.mkdir(parents=True, exist_ok=True)
        self.stage = Path(tempfile.mkdtemp(dir=self.out.parent, prefix=f".{self.out.name}."))
        (self.stage / "sweeps").mkdir()
        (self.stage / "velodyne").mkdir()
        self.period = 1.0 / lidar.rate
        self.meta = {**meta, "lidar": lidar.model_dump(), "labels": {int(k): k.name.lower() for k in Label}}
        self.times: list[float] = []
        self.poses: list[np.ndarray] = []  # the true sensor poses, world
        self.imu: list[np.ndarray] = []
        self.wheels: list[np.ndarray] = []
        self.wheel_geometry: dict | None = None
        self.extrinsic: np.ndarray | None = None
        self.bag = self.view = None
        try:
            from ladfn_sumo.recording import view
            from ladfn_sumo.recording.bag import BagWriter

            self.bag = BagWriter(self.stage / "bag")
            self.view = view.RunView(self.stage / "run.rrd",
                                     str(meta.get("scene", "run"))) if view.available() else None
            if kiss is not None:
                from kiss_icp.config.parser import write_config

                write_config(kiss, str(self.stage / "kiss_icp.yaml"))
        except BaseException:
            self.discard()
            raise

    def add(self, t: float, tick, estimated: np.ndarray | None = None, path=None, car=None, size=None) -> None:
        """``tick``: a ``cosim.Tick`` (its sweep, inertial samples and the sensor's true pose)
        that ended at ``t`` [s] on the run's clock (0 at the start, the IMU's and the trajectories').
        For the view only: ``estimated`` the sensor's estimated world pose, ``path`` the
        ``ArcSpline`` tracked, ``car`` the true ego (x, y, yaw) and ``size`` its box (l, w, h)."""
        k, scan = len(self.times), tick.scan
        cloud = o3d.t.geometry.PointCloud(o3d.core.Tensor(np.ascontiguousarray(scan.points, dtype=np.float64)))
        cloud.point.time = o3d.core.Tensor((scan.time * self.period).astype(np.float64)[:, None])
        cloud.point.ring = o3d.core.Tensor(scan.ring.astype(np.uint8)[:, None])
        cloud.point.label = o3d.core.Tensor(scan.label.astype(np.uint8)[:, None])
        o3d.t.io.write_point_cloud(str(self.stage / "sweeps" / f"{k:06d}.ply"), cloud)
        kitti = np.zeros((len(scan.points), 4), dtype=np.float32)
        kitti[:, :3] = scan.points
        kitti.tofile(self.stage / "velodyne" / f"{k:06d}.bin")
        self.times.append(float(t))
        self.poses.append(np.array(tick.sensor, dtype=np.float64))
        self.bag.sweep(t - self.period, scan.points, scan.ring, scan.label, scan.time * self.period)
        self.bag.truth(t, invert(self.poses[0]) @ self.poses[-1])
        if tick.imu is not None:
            s = tick.imu
            self.imu.append(np.column_stack([s.time, s.gyro, s.accel, s.rest.astype(float)]))
            self.extrinsic = s.extrinsic
            self.bag.imu(s)
        if tick.wheels is not None:
            w = tick.wheels
            self.wheels.append(np.column_stack([w.time, w.speed]))
            self.wheel_geometry = self.wheel_geometry or {"radius_m": w.radius, "track_m": w.track,
                                                          "axle_m": list(w.axle), "teeth": w.teeth,
                                                          "wheels": ["rear_left", "rear_right"]}
            self.bag.wheels(w)
        if self.view is not None:
            along = np.linspace(0.0, path.length, min(600, int(path.length / 2.0) + 2)) if path is not None else None
            self.view.add(t, tick, estimated, path.position(along) if path is not None else None)
            if car is not None and size is not None:
                self.view.ego(car.x, car.y, car.yaw, size)

    def finish(self) -> Path:
        """Write the trajectories and ``meta.json`` and move the recording into place."""
        self.bag.close()
        if self.view is not None:
            self.view.close()
        times, world = np.array(self.times), np.array(self.poses).reshape(-1, 4, 4)
        first = world[0] if len(world) else np.eye(4)
        local = invert(first) @ world
        (self.stage / "poses.txt").write_text("".join(" ".join(f"{v:.9e}" for v in p[:3].ravel()) + "\n"
                                                      for p in local))
        (self.stage / "times.txt").write_text("".join(f"{t:.6f}\n" for t in times))
        (self.stage / "gt.tum").write_text(tum_text(times, local))
        if self.imu:
            rows = np.vstack(self.imu)
            header = "time,gyro_x,gyro_y,gyro_z,accel_x,accel_y,accel_z,rest"
            np.savetxt(self.stage / "imu.csv", rows, delimiter=",", header=header, comments="",
                       fmt=["%.17g"] * 7 + ["%d"])  # every digit: a replay gets the samples the loop had
        if self.wheels:
            np.savetxt(self.stage / "wheels.csv", np.vstack(self.wheels), delimiter=",",
                       header="time,rear_left,rear_right", comments="", fmt="%.17g")
        from ladfn_sumo.recording.bag import EPOCH, TOPICS

        meta = {**self.meta, "sweeps": len(times), "bag": {"topics": TOPICS, "clock_offset_s": EPOCH},
                "sweep_period_s": self.period, "first_sweep_world": first.tolist(),
                "imu_in_lidar": None if self.extrinsic is None else np.asarray(self.extrinsic).tolist(),
                "wheels": self.wheel_geometry,
                "frames": {"sweeps": "lidar at each point's firing instant", "poses": "lidar at the sweep's end, "
                           "in the first sweep's lidar frame", "imu": "imu axes (imu_in_lidar: its pose in the lidar)"}}
        (self.stage / "meta.json").write_text(json.dumps(meta, indent=2) + "\n")
        if self.out.is_dir():
            self.out.rmdir()  # empty: checked when the recording began
        self.stage.replace(self.out)
        return self.out

    def discard(self) -> None:
        for part in (self.bag, self.view):
            try:
                if part is not None:
                    part.close()
            except Exception:  # noqa: BLE001 - closed already, or broken with the run: the folder goes anyway
                pass
        shutil.rmtree(self.stage, ignore_errors=True)


@dataclass(frozen=True)
class RecordedSweep:
    points: np.ndarray  # (n, 3) [m] sensor frame at each point's firing instant
    time: np.ndarray  # (n,) fraction of the sweep in [0, 1), as the LIDAR's Scan has it
    ring: np.ndarray  # (n,) uint8
    label: np.ndarray  # (n,) uint8


def load_recording(folder: Path):
    """A recording's meta, its sweeps (a generator) and true poses (first sweep's frame): replay input."""
    folder = Path(folder)
    meta = json.loads((folder / "meta.json").read_text())
    period = meta["sweep_period_s"]

    def sweeps():
        for k in range(meta["sweeps"]):
            cloud = o3d.t.io.read_point_cloud(str(folder / "sweeps" / f"{k:06d}.ply"))
            yield RecordedSweep(cloud.point.positions.numpy().astype(np.float64),
                                cloud.point.time.numpy().ravel() / period,
                                cloud.point.ring.numpy().ravel().astype(np.uint8),
                                cloud.point.label.numpy().ravel().astype(np.uint8))

    rows = np.loadtxt(folder / "poses.txt", ndmin=2)
    poses = np.tile(np.eye(4), (len(rows), 1, 1))
    poses[:, :3, :] = rows.reshape(-1, 3, 4)
    return meta, sweeps(), poses
