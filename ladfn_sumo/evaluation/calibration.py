"""Open-loop odometry runs: the ego driven at constant speed along a fixed lateral line
(no estimate feeds back), so drift depends only on the world, the traffic and the
estimator. ``tools/calibrate_odometry.py`` tabulates them per backend."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ladfn_sumo.cosim import CoSimulation
from ladfn_sumo.geometry import invert
from ladfn_sumo.odometry.base import OdometryConfig, make_odometry
from ladfn_sumo.odometry.filtering import drop_vehicles
from ladfn_sumo.sensor.lidar import LidarConfig
from ladfn_sumo.simulation.scenario import load_scenario
from ladfn_sumo.simulation.scripted import ScriptedEgo


@dataclass(frozen=True)
class OpenLoopRun:
    gt: np.ndarray  # (n, 4, 4) sensor poses in the odometry frame (first = I)
    est: np.ndarray  # (n, 4, 4) the odometry's estimates
    seconds_per_sweep: float  # wall time of registration alone


def drive_open_loop(
    scenario_path: Path,
    odometry: OdometryConfig,
    lateral: float | None = None,
    distance: float | None = None,
    filter_vehicles: bool = False,
    seed: int = 0,
    lidar: LidarConfig | None = None,
    ramp: float = 2.0,
) -> OpenLoopRun:
    """Drive ``distance`` metres (default: the ego's run length) along Y = ``lateral``
    (default: the ego's start lane), from rest to the scenario's cruise speed in ``ramp``
    seconds, and register every sweep."""
    import time

    scenario = load_scenario(scenario_path)
    lidar = lidar or LidarConfig()
    with CoSimulation(scenario, seed, lidar=lidar) as sim:
        box = sim.start()
        s0, start_lateral = sim.frame.to_frenet(np.array([[box.x, box.y]]))[0]
        ego = ScriptedEgo(sim.frame, s0, start_lateral if lateral is None else lateral, scenario.cruise_speed, ramp)
        dt = sim.step_length
        length = distance or scenario.run_length or 100.0
        ticks = int(round((length / scenario.cruise_speed + 0.5 * ramp) / dt))
        sim.tick(ego.pose(0.0))  # settle on the line; this sweep is not used
        estimator = make_odometry(odometry, lidar)
        gt, est, spent = [], [], 0.0
        for k in range(1, ticks + 1):
            scan = sim.tick(ego.pose(k * dt)).scan
            if filter_vehicles:
                scan = drop_vehicles(scan)
            clock = time.perf_counter()
            est.append(estimator.register(scan.points, scan.time, scan.ring))
            spent += time.perf_counter() - clock
            gt.append(sim.sensor_pose(sim.ego_pose))
    gt = np.asarray(gt)
    gt = np.einsum("ij,njk->nik", invert(gt[0]), gt)
    return OpenLoopRun(gt, np.asarray(est), spent / ticks)
