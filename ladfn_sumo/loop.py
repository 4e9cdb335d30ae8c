"""The closed loop: SUMO + world + LIDAR -> odometry -> (planner) -> spline + Stanley ->
bicycle -> SUMO, one 0.1 s tick at a time.

The controllers see only the *estimated* pose (the odometry's, mapped into the world
through the known start pose); the bicycle moves the true ego in SUMO. Collisions (true
ego box against the traffic boxes, and against the footprints of buildings, tree trunks
and poles) and road departure (true centre beyond a road edge) are judged on the truth.
The ego starts from rest, as a LIDAR odometry must.

Methods: ``stanley`` (Vanilla Stanley: its start lane's centre at the speed of the
traffic within ``traffic_radius``, the cruise speed when none) and ``ladfn`` (the PPO
planner's waypoints, replanned every ``replan_every`` seconds; between plans the speed
controller follows the plan's commanded speeds step by step, as the MDP assumed).
``filter`` is "+F". With the ``oracle`` odometry the "estimate" is the truth.
"""

from __future__ import annotations

import gc
import math
import time
from dataclasses import dataclass, field

import numpy as np
import shapely
from shapely.geometry import Polygon

from ladfn_sumo.config import RunConfig
from ladfn_sumo.control.spline import ArcSpline, trackable_waypoints
from ladfn_sumo.control.stanley import StanleyController
from ladfn_sumo.control.vehicle import BicycleState, bicycle_step, speed_command
from ladfn_sumo.cosim import CoSimulation
from ladfn_sumo.errors import ScenarioError
from ladfn_sumo.evaluation.metrics import after_start, drift_metrics, drift_over_time, path_length
from ladfn_sumo.geometry import boxes_overlap, invert, planar_pose, transform_points, voxel_keys, voxel_pick, yaw_of
from ladfn_sumo.odometry import features
from ladfn_sumo.odometry.base import make_odometry
from ladfn_sumo.odometry.filtering import drop_vehicles
from ladfn_sumo.planning.mdp import PlannerState
from ladfn_sumo.simulation.scenario import Scenario
from ladfn_sumo.simulation.vehicles import VehicleBox
from ladfn_sumo.world.labels import Label

MAP_VOXEL = 0.3  # [m] the accumulated map's resolution
MAP_EVERY = 5  # ticks between sweeps added to the map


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
    layout: object = None
    ego_id: str = ""
    stage_ticks: dict[str, np.ndarray] = field(default_factory=dict)  # [s] per stage and tick; "tick": the whole
    trace: dict[str, np.ndarray] = field(default_factory=dict)  # per tick, TRACE's columns (trace.csv)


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
}


class ClosedLoop:
    def __init__(self, scenario: Scenario, config: RunConfig) -> None:
        self.scenario = scenario
        self.config = config
        self.sim = CoSimulation(scenario, config.run.seed, config.world, config.casting, config.lidar, config.sumo)
        self._truth = np.eye(4)  # the true sensor pose in the odometry frame, this tick (the oracle's)
        self.odometry = make_odometry(config.odometry, config.lidar, truth=lambda: self._truth)
        self.stanley = StanleyController(config.stanley)
        self.planner = None
        if config.run.method == "ladfn":
            from ladfn_sumo.planning.planner import Planner

            self.planner = Planner(config.planner)

    def run(self, progress=None) -> RunResult:
        try:
            return self._run(progress)
        finally:
            gc.unfreeze()
            self.sim.close()

    def _run(self, progress) -> RunResult:
        cfg, sim = self.config, self.sim
        box = sim.start()
        gc.collect()  # the world, the models and the modules live for the whole run: out of the
        gc.freeze()  # collector's sight, so its full passes (0.6 s a run of scene 3) scan only the run's own objects
        frame = sim.frame
        s0, y0 = frame.to_frenet(np.array([[box.x, box.y]]))[0]
        goal = self._goal(s0)
        dt = cfg.sumo.step_length
        timeout = cfg.run.timeout or (goal - s0) / 2.0 + 30.0
        true = BicycleState(box.x, box.y, box.yaw, 0.0)
        mount = sim.mount
        start_sensor = None  # the first sweep's pose: the odometry frame's identity
        lane_y = min(frame.section(s0).lane_centres, key=lambda c: abs(c - y0))
        path = self._lane_path(s0, goal, lane_y)  # Vanilla Stanley's, and LADFN's during planner.start_hold
        est = np.eye(4)
        est_box = (box.x, box.y, box.yaw)
        y_c, next_plan, target_speed = 0.0, 0.0, self.scenario.cruise_speed
        plan_start, speeds = 0.0, np.array([target_speed])  # the plan's commanded speed per planner step
        min_gap = math.inf
        record = _Recorder()
        timing = sim.timing
        end_reason, teleported, t, hit = "timeout", set(), 0.0, None
        obstacles = sim.static.layout.obstacles
        solid = shapely.STRtree([o.footprint for o in obstacles])  # once: the static world does not move
        traffic: tuple[VehicleBox, ...] = ()  # as the last tick left it
        while True:
            clock = time.perf_counter()
            if self.planner is not None and t >= cfg.planner.start_hold:
                if t >= next_plan:
                    path, speeds = self._ladfn_path(est_box, true, traffic, y_c)
                    plan_start, next_plan = t, t + cfg.planner.replan_every
                k = int((t - plan_start) / cfg.planner.step_duration + 1e-9)
                target_speed = float(speeds[min(k, len(speeds) - 1)])
            else:
                target_speed = self._traffic_speed(true, traffic)
            clock = _lap(timing, "planner", clock)
            steer = self.stanley.steer(*est_box, true.speed, path)
            accel = speed_command(cfg.speed, true.speed, target_speed)
            true = bicycle_step(true, steer, accel, dt, cfg.stanley.wheelbase, cfg.stanley.max_steer_rate)
            clock = _lap(timing, "control", clock)
            tick = sim.tick((true.x, true.y, true.yaw))
            traffic = tick.traffic
            t += dt
            teleported.update(tick.events.teleported)
            scan = drop_vehicles(tick.scan) if cfg.run.filter else tick.scan
            clock = time.perf_counter()
            found = features.extract(scan.points, scan.ring)
            clock = _lap(timing, "features", clock)
            sensor_now = sim.sensor_pose((true.x, true.y, true.yaw))
            if start_sensor is None:
                start_sensor = sensor_now
            self._truth = invert(start_sensor) @ sensor_now
            est = self.odometry.register(scan.points, scan.time, scan.ring, found=found)
            clock = _lap(timing, "odometry", clock)
            world_sensor = start_sensor @ est
            est_pose = world_sensor @ invert(mount)
            est_box = (float(est_pose[0, 3]), float(est_pose[1, 3]), yaw_of(est_pose))
            edges = transform_points(world_sensor, scan.points[found.less_sharp])
            (s_est, _), = frame.to_frenet(np.array([est_box[:2]]))
            road = frame.section(s_est)
            scale = cfg.run.yc_scale or 0.5 * (road.edge_left - road.edge_right)
            y_c = features.feature_centroid(frame.to_frenet(edges[:, :2])[:, 1], scale) if len(edges) else 0.0
            record.add(t, self._truth, est, (true.x, true.y), est_box[:2], tick.traffic)
            hits = len(tick.scan.label)
            record.trace(speed_ms=true.speed, target_ms=target_speed, y_c=y_c,
                         vehicle_share=float(np.count_nonzero(tick.scan.label == Label.VEHICLE)) / max(hits, 1))
            if record.count % MAP_EVERY == 1:
                record.map_add(transform_points(world_sensor, scan.points))
            _lap(timing, "record", clock)
            record.clock(timing)
            s_true, y_true = frame.to_frenet(np.array([[true.x, true.y]]))[0]
            if progress is not None:
                progress(min(s_true - s0, goal - s0), goal - s0)
            if tick.events.ego_removed:
                end_reason = "sumo: ego removed"
                break
            mine = _footprint(true.x, true.y, true.yaw, box.length, box.width)
            gaps = [mine.distance(_footprint(v.x, v.y, v.yaw, v.length, v.width)) for v in tick.traffic]
            min_gap = min([min_gap] + gaps)
            record.trace(gap_m=min(gaps) if gaps else math.nan)
            crash = _collision((true.x, true.y, true.yaw, box.length, box.width), mine, tick.traffic, solid, obstacles)
            if crash is not None:
                end_reason, hit = crash
                break
            section = frame.section(s_true)
            if not section.edge_right <= y_true <= section.edge_left:
                end_reason = "road departure"
                break
            if s_true >= goal:
                end_reason = "goal"
                break
            if t >= timeout:
                break
        return record.result(self, end_reason, hit, sorted(teleported), dict(timing), t, min_gap)

    def _goal(self, s0: float) -> float:
        frame, margin = self.sim.frame, self.config.run.goal_margin
        run_length = self.scenario.run_length or frame.length - s0 - margin
        if s0 + run_length + margin > frame.length:
            raise ScenarioError(self.scenario.config_path, f"the ego's route is {frame.length - s0:.0f} m long from its "
                                f"start; it needs ladfn.run_length ({run_length:g} m) + {margin:g} m")
        return s0 + run_length

    def _lane_path(self, s0: float, goal: float, lane_y: float) -> ArcSpline:
        s = np.arange(s0 - 5.0, goal + self.config.run.goal_margin, 2.0)
        return ArcSpline(self.sim.frame.to_world(np.column_stack([s, np.full_like(s, lane_y)])))

    def _traffic_speed(self, true: BicycleState, traffic: tuple[VehicleBox, ...]) -> float:
        near = [v.speed for v in traffic if math.hypot(v.x - true.x, v.y - true.y) <= self.config.run.traffic_radius]
        return float(np.mean(near)) if near else self.scenario.cruise_speed

    def _ladfn_path(self, est_box, true: BicycleState, traffic, y_c) -> tuple[ArcSpline, np.ndarray]:
        """The planner's path, on the estimated pose, and its commanded speeds [m/s] per
        planner step; traffic as the sensor sees it (relative to the true ego) placed
        around the estimated ego, with its boxes' sizes; the ego's speed its own (wheel
        odometry), as the speed controller uses it."""
        frame, pc = self.sim.frame, self.config.planner
        (x_e, y_e), = frame.to_frenet(np.array([est_box[:2]]))
        section = frame.section(x_e)
        cars = []
        placed = planar_pose(*est_box) @ invert(planar_pose(true.x, true.y, true.yaw))  # world seen from the estimate
        for v in traffic:
            p = placed @ np.array([v.x, v.y, 0.0, 1.0])
            (xv, yv), = frame.to_frenet(p[None, :2])
            if abs(xv - x_e) < 60.0:
                cars.append((xv - x_e, yv, v.speed * pc.step_duration, v.length, v.width))
        state = PlannerState(0.0, float(y_e), float(y_c), section.edge_left - pc.edge_clearance,
                             section.edge_right + pc.edge_clearance,
                             np.array(cars, dtype=float).reshape(-1, 5), true.speed * pc.step_duration)
        plan = self.planner.plan(state)
        waypoints = trackable_waypoints(plan.waypoints, self.planner.smoothing, pc.max_lateral_slope)
        world = frame.to_world(np.column_stack([waypoints[:, 0] + x_e, waypoints[:, 1]]))
        world[0] = est_box[:2]
        self.stanley.reset()
        return ArcSpline(world), plan.speeds


def _lap(timing: dict, stage: str, since: float) -> float:
    now = time.perf_counter()
    timing[stage] += now - since
    return now


def _footprint(x: float, y: float, yaw: float, length: float, width: float) -> Polygon:
    c, s = math.cos(yaw), math.sin(yaw)
    corners = [(dx * length / 2, dy * width / 2) for dx, dy in ((1, 1), (1, -1), (-1, -1), (-1, 1))]
    return Polygon([(x + c * a - s * b, y + s * a + c * b) for a, b in corners])


def _collision(box, mine: Polygon, traffic, solid: shapely.STRtree, obstacles) -> tuple[str, str] | None:
    """(end reason, what was hit) when the ego's box (x, y, yaw, length, width; ``mine`` its
    footprint) meets a vehicle's (``geometry.boxes_overlap``, the planner's MDP's test too)
    or static structure."""
    for v in traffic:
        if boxes_overlap(box, (v.x, v.y, v.yaw, v.length, v.width)):
            return "collision", f"vehicle {v.id}"
    struck = solid.query(mine, predicate="intersects")
    if len(struck):
        first = obstacles[int(np.min(struck))]
        return "collision_static", f"{first.label} {first.id}"
    return None


class _Recorder:
    def __init__(self) -> None:
        self.times, self.gt, self.est, self.gt_xy, self.est_xy = [], [], [], [], []
        self.traffic: dict[str, list[tuple[float, float]]] = {}
        self._rows: list[dict] = []  # trace values measured during the tick, a dict a tick
        self._map: list[np.ndarray] = []  # points of voxels not mapped before
        self._mapped = np.zeros(0, dtype=np.int64)  # sorted voxel keys of the map
        self._clock: list[tuple[float, dict]] = [(time.perf_counter(), {})]  # wall clock and stage totals a tick

    def clock(self, timing: dict) -> None:
        """Mark the end of a tick: its wall time and its share of each stage follow."""
        self._clock.append((time.perf_counter(), dict(timing)))

    def stage_ticks(self) -> dict[str, np.ndarray]:
        walls, totals = zip(*self._clock)
        stages = sorted(set().union(*totals))
        ticks = {stage: np.diff([t.get(stage, 0.0) for t in totals]) for stage in stages}
        ticks["tick"] = np.diff(walls)
        return ticks

    @property
    def count(self) -> int:
        return len(self.times)

    def add(self, t, gt, est, gt_xy, est_xy, traffic) -> None:
        self.times.append(t)
        self.gt.append(gt)
        self.est.append(est.copy())
        self.gt_xy.append(gt_xy)
        self.est_xy.append(est_xy)
        for v in traffic:
            self.traffic.setdefault(v.id, []).append((v.x, v.y))
        self._rows.append({})

    def trace(self, **values: float) -> None:
        """Values of this tick's trace.csv row (TRACE)."""
        self._rows[-1].update(values)

    def trace_columns(self, frame, gt: np.ndarray, est: np.ndarray) -> dict[str, np.ndarray]:
        times = np.asarray(self.times)
        true_frenet = frame.to_frenet(np.asarray(self.gt_xy))
        est_frenet = frame.to_frenet(np.asarray(self.est_xy))
        yaw_error = np.degrees(np.remainder(np.arctan2(est[:, 1, 0], est[:, 0, 0]) - np.arctan2(gt[:, 1, 0], gt[:, 0, 0])
                                            + np.pi, 2 * np.pi) - np.pi)
        columns = {"t": times, "s_m": true_frenet[:, 0] - true_frenet[0, 0], "y_m": true_frenet[:, 1],
                   "y_est_m": est_frenet[:, 1], "yaw_rate_deg_s": np.r_[0.0, _yaw_rates(gt, times)],
                   "xy_error_m": drift_over_time(gt, est), "yaw_error_deg": yaw_error}
        for name in TRACE.keys() - columns.keys():  # the rest were measured tick by tick (trace)
            columns[name] = np.array([row.get(name, np.nan) for row in self._rows], dtype=float)
        return {name: columns[name] for name in TRACE}

    def map_add(self, points: np.ndarray) -> None:
        """The first point of each voxel not mapped yet (what is mapped stays put)."""
        points = points[voxel_pick(points, MAP_VOXEL)]
        keys = voxel_keys(points, MAP_VOXEL)
        at = np.minimum(np.searchsorted(self._mapped, keys), max(len(self._mapped) - 1, 0))
        fresh = ~(self._mapped[at] == keys) if len(self._mapped) else np.ones(len(keys), dtype=bool)
        self._map.append(points[fresh])
        new = np.sort(keys[fresh])
        self._mapped = np.insert(self._mapped, np.searchsorted(self._mapped, new), new)

    def result(self, loop: ClosedLoop, end_reason: str, hit: str | None, teleported: list[str], timing: dict,
               duration: float, min_gap: float) -> RunResult:
        cfg = loop.config
        gt, est = np.asarray(self.gt), np.asarray(self.est)
        metrics = drift_metrics(gt, est).as_dict()
        later = after_start(gt, est, np.asarray(self.times))  # the route's drift, without the start ramp's
        for key in ("avg_drift_m", "final_drift_m", "yaw_offset_deg", "distance_m"):
            metrics[f"after_start_{key}"] = None if later is None else getattr(later, key)
        rate = _yaw_rates(gt, np.asarray(self.times))
        metrics.update({
            # how hard the true car turns [deg/s]: what the planner's path asks of the estimator
            "yaw_rate_rms_deg_s": round(float(np.sqrt(np.mean(rate**2))), 3) if len(rate) else 0.0,
            "yaw_rate_max_deg_s": round(float(np.abs(rate).max()), 3) if len(rate) else 0.0,
            "collision": end_reason in ("collision", "collision_static"),
            "end_reason": end_reason,
            "collided_with": hit,  # "vehicle <SUMO id>", "building <polygon id>", "tree …", "pole …", or None
            "min_gap_m": round(min_gap, 3) if math.isfinite(min_gap) else None,  # true boxes, ego to traffic; None: none seen
            "world_overlaps": len(loop.sim.static.layout.overlaps),  # shapes drawn onto the road (world.overlaps)
            "method": cfg.run.method,
            "filter": cfg.run.filter,
            "odometry": cfg.odometry.backend,
            "lidar_range_m": cfg.lidar.range,
            "seed": cfg.run.seed,
            "scene": loop.scenario.name,
            "duration_s": round(duration, 3),
            "ticks": len(self.times),
            "teleported": teleported,
        })
        points = np.vstack(self._map) if self._map else np.zeros((0, 3))
        return RunResult(metrics, np.asarray(self.times), gt, est, np.asarray(self.gt_xy), np.asarray(self.est_xy),
                         self.traffic, points, timing, loop.sim.static.layout, loop.scenario.ego_id, self.stage_ticks(),
                         self.trace_columns(loop.sim.frame, gt, est))


def _yaw_rates(poses: np.ndarray, times: np.ndarray) -> np.ndarray:
    """(n - 1,) [deg/s] the heading's rate between consecutive poses."""
    yaw = np.unwrap(np.arctan2(poses[:, 1, 0], poses[:, 0, 0]))
    return np.degrees(np.diff(yaw) / np.maximum(np.diff(times), 1e-9))


def drift_profile(result: RunResult) -> tuple[np.ndarray, np.ndarray]:
    """Distance travelled [m] and xy drift [m] at each tick."""
    return path_length(result.gt), drift_over_time(result.gt, result.est)
