"""What a run keeps, tick by tick, and the result it becomes: both trajectories (the
odometry frame: TUM files), the true and estimated ego centres, the traffic's tracks,
trace.csv's columns (``TRACE``), the accumulated map and the stages' timing; at the end
the metrics (the paper's drift metrics, after the start, how the run ended).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from ladfn_sumo.config import RunConfig
from ladfn_sumo.control.vehicle import BicycleState
from ladfn_sumo.cosim import Tick
from ladfn_sumo.geometry import transform_points, voxel_keys, voxel_pick
from ladfn_sumo.loop.judge import Verdict
from ladfn_sumo.loop.stages import Command, Estimate, lap
from ladfn_sumo.metrics import after_start, drift_metrics, drift_over_time, path_length
from ladfn_sumo.odometry.names import ESTIMATORS
from ladfn_sumo.simulation.network import RouteFrame
from ladfn_sumo.world.labels import Label
from ladfn_sumo.world.parts import Layout

MAP_VOXEL = 0.3  # [m] the accumulated map's resolution
MAP_EVERY = 5  # ticks between sweeps added to the map

# trace.csv, a row a tick: what the car did, what it was told, what the estimator saw and made of it
TRACE = {
    "t": "[s]",
    "s_m": "true distance along the route from the start [m]",
    "y_m": "true lateral offset from the route's centre line [m], left positive",
    "y_est_m": "the estimate's lateral offset [m]",
    "speed_ms": "true speed [m/s]",
    "target_ms": "commanded speed [m/s]",
    "yaw_rate_deg_s": "true heading rate [deg/s]",
    "xy_error_m": "|estimate - truth| in the ground plane [m]",
    "yaw_error_deg": "estimated - true yaw [deg]",
    "vehicle_share": "share of the sweep's returns on vehicles (before any filter)",
    "y_c": "the planner's feature centroid from this sweep's edges (paper's y_c; + = left)",
    "gap_m": "smallest box-to-box gap to a vehicle [m] (empty: none)",
    "sigma_along_m": "the estimate's 1-sigma position along the route [m] (empty: an estimator without a covariance)",
    "sigma_across_m": "the estimate's 1-sigma position across the route [m]",
    "sigma_yaw_deg": "the estimate's 1-sigma heading [deg]",
}
# and, a judging estimator (odometry.judges) each, xy_error_<name>_m: |its estimate - truth| in the ground plane [m]
LOST = 0.25  # a judge whose xy error exceeds this share of the distance driven (past 20 m) has lost the motion


@dataclass
class RunResult:
    metrics: dict
    times: np.ndarray  # (n,) [s]
    gt: np.ndarray  # (n, 4, 4) sensor poses, odometry frame
    est: np.ndarray  # (n, 4, 4)
    gt_xy: np.ndarray  # (n, 2) true ego centre, world
    est_xy: np.ndarray  # (n, 2) estimated ego centre, world
    traffic: dict[str, list[tuple[float, float]]] = field(default_factory=dict)
    map_points: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    timing: dict[str, float] = field(default_factory=dict)  # [s] per stage
    layout: Layout | None = None
    ego_id: str = ""
    stage_ticks: dict[str, np.ndarray] = field(default_factory=dict)  # [s] per stage and tick; "tick": the whole
    trace: dict[str, np.ndarray] = field(default_factory=dict)  # per tick, TRACE's columns (trace.csv)
    junctions: tuple = ()  # the areas (shapely polygons) of the junctions the route crosses
    work: dict[str, int] = field(default_factory=dict)  # the estimator's counted work (loam: deskew rounds, pairings)
    judges: dict[str, np.ndarray] = field(default_factory=dict)  # each judging estimator's (n, 4, 4) poses


class Recorder:
    def __init__(self, config: RunConfig, scene: str, ego_id: str, frame: RouteFrame, layout: Layout,
                 timing: dict) -> None:
        self.config, self.scene, self.ego_id, self.frame, self.layout = config, scene, ego_id, frame, layout
        self.timing = timing
        self.times, self.gt, self.est, self.gt_xy, self.est_xy = [], [], [], [], []
        self.traffic: dict[str, list[tuple[float, float]]] = {}
        self.teleported: set[str] = set()
        self._rows: list[dict] = []  # trace values measured during the tick, a dict a tick
        self._map: list[np.ndarray] = []  # points of voxels not mapped before
        self._mapped = np.zeros(0, dtype=np.int64)  # sorted voxel keys of the map
        self._clock: list[tuple[float, dict]] = [(time.perf_counter(), {})]  # wall clock and stage totals a tick
        self.judge_poses: dict[str, list[np.ndarray]] = {name: [] for name in config.odometry.judges}

    def add(self, t: float, tick: Tick, seen: Estimate, car: BicycleState, command: Command) -> None:
        """One tick: its poses, traffic, trace values and (every MAP_EVERY-th) map points."""
        clock = time.perf_counter()
        self.times.append(t)
        self.gt.append(seen.truth)
        self.est.append(seen.pose.copy())
        for name, pose in seen.judge_poses:
            self.judge_poses[name].append(pose.copy())
        self.gt_xy.append((car.x, car.y))
        self.est_xy.append(seen.box[:2])
        for v in tick.traffic:
            self.traffic.setdefault(v.id, []).append((v.x, v.y))
        self.teleported.update(tick.events.teleported)
        hits = len(tick.scan.label)
        self._rows.append({"speed_ms": car.speed, "target_ms": command.speed, "y_c": seen.y_c,
                           "vehicle_share": float(np.count_nonzero(tick.scan.label == Label.VEHICLE)) / max(hits, 1),
                           **self._sigmas(seen)})
        if len(self.times) % MAP_EVERY == 1:
            self._map_add(transform_points(seen.world_sensor, seen.scan.points))
        lap(self.timing, "record", clock)
        self._clock.append((time.perf_counter(), dict(self.timing)))  # the tick's end: its wall time and stages

    def _sigmas(self, seen: Estimate) -> dict[str, float]:
        """The estimate's 1-sigma along and across the route where it is, and in heading."""
        if seen.covariance is None:
            return {}
        (s_est, _), = self.frame.to_frenet(np.array([seen.box[:2]]))
        heading = float(self.frame.heading(s_est)[0])
        along = np.array([math.cos(heading), math.sin(heading)])
        across = np.array([-along[1], along[0]])
        position = seen.covariance[3:5, 3:5]
        return {"sigma_along_m": math.sqrt(along @ position @ along),
                "sigma_across_m": math.sqrt(across @ position @ across),
                "sigma_yaw_deg": math.degrees(math.sqrt(seen.covariance[2, 2]))}

    def judged(self, verdict: Verdict) -> None:
        self._rows[-1]["gap_m"] = verdict.gap

    def stage_ticks(self) -> dict[str, np.ndarray]:
        walls, totals = zip(*self._clock)
        stages = sorted(set().union(*totals))
        ticks = {stage: np.diff([t.get(stage, 0.0) for t in totals]) for stage in stages}
        ticks["tick"] = np.diff(walls)
        return ticks

    def trace_columns(self, gt: np.ndarray, est: np.ndarray) -> dict[str, np.ndarray]:
        times = np.asarray(self.times)
        true_frenet = self.frame.to_frenet(np.asarray(self.gt_xy))
        est_frenet = self.frame.to_frenet(np.asarray(self.est_xy))
        turned = np.arctan2(est[:, 1, 0], est[:, 0, 0]) - np.arctan2(gt[:, 1, 0], gt[:, 0, 0])
        yaw_error = np.degrees(np.remainder(turned + np.pi, 2 * np.pi) - np.pi)
        columns = {"t": times, "s_m": true_frenet[:, 0] - true_frenet[0, 0], "y_m": true_frenet[:, 1],
                   "y_est_m": est_frenet[:, 1], "yaw_rate_deg_s": np.r_[0.0, yaw_rates(gt, times)],
                   "xy_error_m": drift_over_time(gt, est), "yaw_error_deg": yaw_error}
        for name in TRACE.keys() - columns.keys():  # the rest were measured tick by tick
            columns[name] = np.array([row.get(name, np.nan) for row in self._rows], dtype=float)
        judged = {f"xy_error_{name}_m": drift_over_time(gt, np.asarray(poses))
                  for name, poses in self.judge_poses.items()}
        return {**{name: columns[name] for name in TRACE}, **judged}

    def _map_add(self, points: np.ndarray) -> None:
        """The first point of each voxel not mapped yet (what is mapped stays put)."""
        points = points[voxel_pick(points, MAP_VOXEL)]
        keys = voxel_keys(points, MAP_VOXEL)
        at = np.minimum(np.searchsorted(self._mapped, keys), max(len(self._mapped) - 1, 0))
        fresh = ~(self._mapped[at] == keys) if len(self._mapped) else np.ones(len(keys), dtype=bool)
        self._map.append(points[fresh])
        new = np.sort(keys[fresh])
        self._mapped = np.insert(self._mapped, np.searchsorted(self._mapped, new), new)

    def result(self, verdict: Verdict, duration: float, min_gap: float, signals: dict | None = None,
               work: dict | None = None) -> RunResult:
        cfg = self.config
        gt, est = np.asarray(self.gt), np.asarray(self.est)
        metrics = drift_metrics(gt, est).as_dict()
        later = after_start(gt, est, np.asarray(self.times))  # the route's drift, without the start ramp's
        for key in ("avg_drift_m", "final_drift_m", "yaw_offset_deg", "distance_m"):
            metrics[f"after_start_{key}"] = None if later is None else getattr(later, key)
        rate = yaw_rates(gt, np.asarray(self.times))
        metrics.update({
            # how hard the true car turns [deg/s]: what the planner's path asks of the estimator
            "yaw_rate_rms_deg_s": round(float(np.sqrt(np.mean(rate**2))), 3) if len(rate) else 0.0,
            "yaw_rate_max_deg_s": round(float(np.abs(rate).max()), 3) if len(rate) else 0.0,
            "collision": verdict.end_reason in ("collision", "collision_static"),
            "end_reason": verdict.end_reason,
            "collided_with": verdict.hit,  # "vehicle <SUMO id>", "building <polygon id>", "tree …", "pole …", or None
            # true boxes, ego to traffic; None: none seen
            "min_gap_m": round(min_gap, 3) if math.isfinite(min_gap) else None,
            "world_overlaps": len(self.layout.overlaps),  # shapes drawn onto the road (world.overlaps)
            "method": cfg.run.method,
            "filter": cfg.run.filter,
            "odometry": estimator_name(cfg),
            "lidar_range_m": cfg.lidar.range,
            "seed": cfg.run.seed,
            "scene": self.scene,
            "duration_s": round(duration, 3),
            "ticks": len(self.times),
            "teleported": sorted(self.teleported),
        })
        if signals and self.frame.junctions:  # a route through junctions: what its signals asked and got
            metrics.update(signals)
        judges = {name: np.asarray(poses) for name, poses in self.judge_poses.items()}
        if judges:
            metrics["judges"] = {name: judged_metrics(gt, poses) for name, poses in judges.items()}
        points = np.vstack(self._map) if self._map else np.zeros((0, 3))
        return RunResult(metrics, np.asarray(self.times), gt, est, np.asarray(self.gt_xy), np.asarray(self.est_xy),
                         self.traffic, points, dict(self.timing), self.layout, self.ego_id, self.stage_ticks(),
                         self.trace_columns(gt, est), self.frame.junctions, dict(work or {}), judges)


def judged_metrics(gt: np.ndarray, poses: np.ndarray) -> dict:
    """A judging estimator's drift metrics on the drive (the paper's, APE) and whether it lost
    the motion (``LOST``: its error then measures its own failure, not the path)."""
    metrics = drift_metrics(gt, poses).as_dict()
    along = path_length(gt)
    metrics["lost"] = bool(np.any((drift_over_time(gt, poses) > LOST * along) & (along > 20.0)))
    return metrics


def estimator_name(config: RunConfig) -> str:
    """The estimator as odometry.base.ESTIMATORS names it: loam takes the IMU when the car has one."""
    odometry = config.odometry
    if odometry.backend != "loam":
        return odometry.backend
    imu = "off" if not config.imu.enabled else odometry.loam.imu
    named = [name for name, spec in ESTIMATORS.items()
             if spec["backend"] == "loam" and spec.get("loam", {}).get("imu") == imu]
    return named[0] if named else f"loam (imu: {imu})"


def yaw_rates(poses: np.ndarray, times: np.ndarray) -> np.ndarray:
    """(n - 1,) [deg/s] the heading's rate between consecutive poses."""
    yaw = np.unwrap(np.arctan2(poses[:, 1, 0], poses[:, 0, 0]))
    return np.degrees(np.diff(yaw) / np.maximum(np.diff(times), 1e-9))
