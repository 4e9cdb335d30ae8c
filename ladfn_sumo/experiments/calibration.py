"""Open-loop odometry runs: the ego driven from rest along a fixed lateral line (no
estimate feeds back), so drift depends only on the world, the traffic and the estimator.

The sweeps of a drive are recorded once (``record_open_loop``) and can be registered by
any number of estimators (``replay``): every estimator sees the identical sweeps.
``tools/calibrate_odometry.py`` tabulates drift per backend; ``tools/bench_odometry.py``
compares estimators' speed and drift on the same recordings."""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path

import gtsam
import numpy as np
from scipy.stats import chi2

from ladfn_sumo.cosim import CoSimulation
from ladfn_sumo.geometry import invert
from ladfn_sumo.metrics import drift_metrics
from ladfn_sumo.odometry.base import OdometryConfig, make_odometry
from ladfn_sumo.odometry.filtering import drop_vehicles
from ladfn_sumo.sensor.body import BodyConfig, PlanarMotion
from ladfn_sumo.sensor.imu import ImuConfig, ImuSamples
from ladfn_sumo.sensor.lidar import LidarConfig, Scan
from ladfn_sumo.sensor.wheels import WheelConfig, WheelSpeeds
from ladfn_sumo.simulation.scenario import load_scenario
from ladfn_sumo.simulation.scripted import ScriptedEgo
from ladfn_sumo.world.static import WorldConfig
from ladfn_sumo.world.world import CastingConfig


@dataclass(frozen=True)
class Recording:
    """The sweeps of one open-loop drive, as the estimators receive them."""

    scans: tuple[Scan, ...]  # vehicle points already dropped when the drive was filtered
    gt: np.ndarray  # (n, 4, 4) sensor poses at the sweeps' ends, odometry frame (first = I)
    lidar: LidarConfig
    ramp_sweeps: int  # sweeps until the end of the start ramp
    imu: tuple[ImuSamples | None, ...] = ()  # each sweep's inertial samples (the first's with the pre-roll)
    wheels: tuple[WheelSpeeds | None, ...] = ()  # each sweep's wheel-speed reports


@dataclass(frozen=True)
class OpenLoopRun:
    gt: np.ndarray  # (n, 4, 4) sensor poses in the odometry frame (first = I)
    est: np.ndarray  # (n, 4, 4) the odometry's estimates
    seconds: np.ndarray  # (n,) wall time of each registration
    ramp_sweeps: int
    # (n,) each sweep's NEES of its motion under the estimator's own covariance (NaN: none), or None: no covariance
    nees: np.ndarray | None = None

    @property
    def seconds_per_sweep(self) -> float:
        return float(self.seconds.mean())

    def summary(self) -> dict[str, float]:
        """Drift and height error as % of distance, the xy error at the end of the start
        ramp [m], and registration time per sweep [ms]: median, p90, mean."""
        metrics = drift_metrics(self.gt, self.est)
        ramp = min(max(self.ramp_sweeps, 1), len(self.gt)) - 1  # no ramp (at speed from the start): the first pose
        ms = 1000.0 * self.seconds
        return {
            "drift_pct": min(100.0 * metrics.final_drift_m / metrics.distance_m, 999.0),
            "z_pct": min(100.0 * abs(self.est[-1, 2, 3] - self.gt[-1, 2, 3]) / metrics.distance_m, 999.0),
            "ramp_error_m": float(np.linalg.norm(self.est[ramp, :2, 3] - self.gt[ramp, :2, 3])),
            "ms_median": float(np.median(ms)),
            "ms_p90": float(np.percentile(ms, 90)),
            "ms_mean": float(ms.mean()),
            **({"nees_inside_pct": self.nees_inside()} if self.nees is not None else {}),
        }

    def nees_inside(self) -> float:
        """The share [%] of the sweeps with a covariance whose motion's NEES lies inside the
        chi-square 95 % bound (6 degrees of freedom): 95 for a consistent estimator, more for
        an under-confident one, less for an over-confident one."""
        known = self.nees[np.isfinite(self.nees)]
        return float(100.0 * np.mean(known <= chi2.ppf(0.95, 6))) if len(known) else float("nan")


def record_open_loop(
    scenario_path: Path,
    lateral: float | None = None,
    distance: float | None = None,
    filter_vehicles: bool = False,
    seed: int = 0,
    lidar: LidarConfig | None = None,
    ramp: float = 2.0,
    casting: CastingConfig | None = None,
    shifts: tuple[tuple[float, float, float], ...] = (),
    body: BodyConfig | None = None,
    imu: ImuConfig | None = None,
    wheels: WheelConfig | None = None,
    world: WorldConfig | None = None,
) -> Recording:
    """Drive ``distance`` metres (default: the ego's run length) along Y = ``lateral``
    (default: the ego's start lane), from rest to the scenario's cruise speed in ``ramp``
    seconds, with ``shifts`` (``ScriptedEgo.shifts``: lane changes), and keep every sweep
    and the inertial samples and wheel speeds (``body``, ``imu``, ``wheels``: the sprung body,
    the IMU and the wheel-speed sensors; off when None; ``world``: the static world's settings)."""
    scenario = load_scenario(scenario_path)
    lidar = lidar or LidarConfig()
    with CoSimulation(scenario, seed, world, lidar=lidar, casting=casting, body=body, imu=imu,
                      wheels=wheels) as sim:
        box = sim.start()
        s0, start_lateral = sim.frame.to_frenet(np.array([[box.x, box.y]]))[0]
        ego = ScriptedEgo(sim.frame, s0, start_lateral if lateral is None else lateral, scenario.cruise_speed, ramp,
                          tuple(shifts), (body or BodyConfig()).wheelbase)
        dt = sim.step_length
        length = distance or scenario.run_length or 100.0
        ticks = int(round((length / scenario.cruise_speed + 0.5 * ramp) / dt))
        standing = sim.tick(ego.pose(0.0), _motion(ego, 0.0, 0.0)).imu  # settle on the line; this sweep is not used
        scans, gt, inertial, speeds = [], [], [], []
        for k in range(1, ticks + 1):
            tick = sim.tick(ego.pose(k * dt), _motion(ego, (k - 1) * dt, dt))
            scans.append(drop_vehicles(tick.scan) if filter_vehicles else tick.scan)
            gt.append(tick.sensor)
            inertial.append(ImuSamples.join([standing, tick.imu]) if k == 1 and standing is not None else tick.imu)
            speeds.append(tick.wheels)
    gt = np.asarray(gt)
    return Recording(tuple(scans), np.einsum("ij,njk->nik", invert(gt[0]), gt), lidar, int(round(ramp / dt)),
                     tuple(inertial), tuple(speeds) if wheels is not None and wheels.enabled else ())


def _motion(ego: ScriptedEgo, t: float, dt: float) -> PlanarMotion:
    """The scripted ego's motion from t to t + dt: the box centre's speeds and slips at the
    tick's ends (the rear axle rolls along the heading); the first tick stands still."""
    if dt <= 0.0:
        yaw = ego.pose(t)[2]
        return PlanarMotion(yaw, 0.0, 0.0, 0.0, 0.0, 0.1)
    return PlanarMotion.between(ego.pose(t)[2], ego.pose(t + dt)[2], ego.box_speed(t), ego.box_speed(t + dt),
                                ego.slip(t), dt, ego.slip(t + dt))


def replay(recording: Recording, odometry: OdometryConfig) -> OpenLoopRun:
    """Register every sweep of ``recording`` with a fresh estimator, timing each."""
    estimator = make_odometry(odometry, recording.lidar)
    covariance = getattr(estimator, "increment_covariance", None)
    est, seconds, nees = [], [], []
    for k, scan in enumerate(recording.scans):
        imu = recording.imu[k] if recording.imu else None
        wheels = recording.wheels[k] if recording.wheels else None
        clock = time.perf_counter()
        est.append(estimator.register(scan.points, scan.time, scan.ring, imu=imu, wheels=wheels))
        seconds.append(time.perf_counter() - clock)
        moved = covariance() if covariance is not None and k > 0 else None  # after the clock: not registration time
        nees.append(increment_nees(recording.gt[k - 1:k + 1], np.asarray(est[-2:]), moved) if moved is not None
                    else np.nan)
    return OpenLoopRun(recording.gt, np.asarray(est), np.asarray(seconds), recording.ramp_sweeps,
                       np.asarray(nees) if np.isfinite(nees).any() else None)


def increment_nees(gt: np.ndarray, est: np.ndarray, covariance: np.ndarray) -> float:
    """The normalised estimation error squared of one sweep's motion: the estimated motion
    est[0]^-1 est[1] against the true gt[0]^-1 gt[1], as GTSAM's local coordinates (a
    rotation and a translation in the motion's own axes), under ``covariance`` (6x6, the
    same coordinates)."""
    moved = gtsam.Pose3(invert(est[0]) @ est[1])
    error = np.asarray(moved.localCoordinates(gtsam.Pose3(invert(gt[0]) @ gt[1])))
    return float(error @ np.linalg.solve(covariance, error))


def drive_open_loop(scenario_path: Path, odometry: OdometryConfig, **drive) -> OpenLoopRun:
    """Record a drive (``record_open_loop``'s arguments) and register it."""
    return replay(record_open_loop(scenario_path, **drive), odometry)
