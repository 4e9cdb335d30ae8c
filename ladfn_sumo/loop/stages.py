"""The stages of one tick, each a small object with typed inputs and outputs:

- ``Estimator`` (estimate): "+F", the edge features, the odometry's pose, y_c;
- ``Decider`` (decide): the path to track and the speed to drive — Vanilla Stanley's
  lane at the traffic's speed, or the planner's waypoints and commanded speeds;
- ``Actuator`` (act): Stanley's steering on the *estimated* pose, the speed controller
  and the kinematic bicycle that moves the *true* car.

Sensing is ``CoSimulation.tick``, judging ``judge.Judge`` and recording ``recorder.Recorder``.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from ladfn_sumo.config import RunConfig
from ladfn_sumo.control.spline import ArcSpline, trackable_waypoints
from ladfn_sumo.control.stanley import StanleyController
from ladfn_sumo.control.vehicle import BicycleState, bicycle_step, speed_command
from ladfn_sumo.cosim import Tick
from ladfn_sumo.geometry import invert, planar_pose, transform_points, yaw_of
from ladfn_sumo.loop.route import (
    CURVE_ACCEL,
    EXIT,
    LATERAL_LIMIT,
    SETTLE,
    LanePlan,
    change_length,
    signal_says_stop,
    stop_speed,
)
from ladfn_sumo.odometry import features
from ladfn_sumo.odometry.base import make_judges, make_odometry
from ladfn_sumo.odometry.filtering import drop_vehicles
from ladfn_sumo.planning.mdp import PlannerState
from ladfn_sumo.planning.planner import PlannerConfig
from ladfn_sumo.sensor.lidar import Scan
from ladfn_sumo.simulation.network import RoadSection, RouteFrame
from ladfn_sumo.simulation.vehicles import VehicleBox

STOP_MARGIN = 1.0  # [m] the front stops this far before a stop line
MIN_GAP = 2.5  # [m] kept to the vehicle ahead at a standstill (SUMO's default minGap)
LAG = 1.0  # [s] the speed controller's time constant (1 / speed.gain): the bends ahead it must slow for
SAME_WAY = math.cos(math.radians(45.0))  # a vehicle within 45 deg of the ego's heading goes its way
# [m] LADFN in a lane that does not lead through the junction ahead hands back to the route's lanes this far
# before its move to one that does begins: room to wait there for a gap, as a planned change does (the junction
# benchmark: handed back 30 m before the junction, its move did not yield and met a van, 2 of 30 routes)
REJOIN = 15.0


def lap(timing: dict, stage: str, since: float) -> float:
    """Add the time since ``since`` to ``timing[stage]``; returns now."""
    now = time.perf_counter()
    timing[stage] += now - since
    return now


@dataclass(frozen=True)
class Estimate:
    """What the estimator made of a sweep: all the controllers ever see of the pose."""

    box: tuple[float, float, float]  # the estimated ego box centre x, y [m] and yaw [rad], world
    pose: np.ndarray  # 4x4 estimated sensor pose, odometry frame
    truth: np.ndarray  # 4x4 true sensor pose, odometry frame
    world_sensor: np.ndarray  # 4x4 estimated sensor pose, world
    scan: Scan | None  # the sweep as the odometry received it (+F: without vehicle points); None before the first
    y_c: float  # the paper's feature centroid of this sweep's edges, in [-1, 1]
    judge_poses: tuple[tuple[str, np.ndarray], ...] = ()  # each judging estimator's 4x4 sensor pose: never steers
    # 6x6 the estimate's covariance (rotation, translation about the sensor, world axes; the fused graph's), or None
    covariance: np.ndarray | None = None

    @staticmethod
    def at_rest(box: VehicleBox) -> "Estimate":
        """Before the first sweep: the known start pose, no features yet."""
        return Estimate((box.x, box.y, box.yaw), np.eye(4), np.eye(4), np.eye(4), None, 0.0)


class Estimator:
    def __init__(self, config: RunConfig, timing: dict) -> None:
        self.truth = np.eye(4)  # the true sensor pose in the odometry frame, this tick (the oracle's)
        self.odometry = make_odometry(config.odometry, config.lidar, truth=lambda: self.truth)
        self.judges = make_judges(config.odometry, config.lidar)  # on the same sweeps, each its own state
        self.filter = config.run.filter
        self.yc_scale = config.run.yc_scale
        self.timing = timing
        self._start: np.ndarray | None = None  # the first sweep's world pose: the odometry frame's identity
        self._graph = 0.0  # [s] the fused graph's time so far (odometry.graph_seconds)

    def __call__(self, tick: Tick, mount: np.ndarray, frame: RouteFrame) -> Estimate:
        """``tick``: the sweep, its inertial samples and the LIDAR's true pose at its end
        (the oracle's, and the truth recorded); ``mount``: the LIDAR's pose on the ego."""
        scan = drop_vehicles(tick.scan) if self.filter else tick.scan
        clock = time.perf_counter()
        found = features.extract(scan.points, scan.ring)
        clock = lap(self.timing, "features", clock)
        if self._start is None:
            self._start = tick.sensor
        self.truth = invert(self._start) @ tick.sensor
        pose = self.odometry.register(scan.points, scan.time, scan.ring, found=found, imu=tick.imu, wheels=tick.wheels)
        clock = lap(self.timing, "odometry", clock)
        graph = getattr(self.odometry, "graph_seconds", None)
        if graph is not None:  # the fused graph's share of the odometry: a stage of its own
            self.timing["graph"] += graph - self._graph
            self.timing["odometry"] -= graph - self._graph
            self._graph = graph
        judge_poses = self._judge(scan, found, tick, pose)
        clock = lap(self.timing, "judges", clock)
        world_sensor = self._start @ pose
        ego = world_sensor @ invert(mount)
        box = (float(ego[0, 3]), float(ego[1, 3]), yaw_of(ego))
        y_c = self._centroid(transform_points(world_sensor, scan.points[found.less_sharp]), box, frame)
        lap(self.timing, "features", clock)
        covariance = getattr(self.odometry, "covariance", None)
        if covariance is not None:
            turn = np.kron(np.eye(2), self._start[:3, :3])  # odometry frame -> world
            covariance = turn @ covariance @ turn.T
        return Estimate(box, pose, self.truth, world_sensor, scan, y_c, judge_poses, covariance)

    def _judge(self, scan: Scan, found, tick: Tick, pose: np.ndarray) -> tuple[tuple[str, np.ndarray], ...]:
        """Each judge's pose after this sweep: the sweep the driving estimator got, as copies
        (nothing a judge does reaches the drive); a judge that is the driving estimator's
        configuration has its ``pose``."""
        return tuple((name, pose.copy() if judge is None else
                      judge.register(scan.points.copy(), scan.time.copy(), scan.ring.copy(), found=found, imu=tick.imu,
                                     wheels=tick.wheels))
                     for name, judge in self.judges.items())

    def work(self) -> dict[str, int]:
        """The estimator's counted work so far (loam: deskew rounds, pairings, retries; others:
        none)."""
        return dict(getattr(self.odometry, "counts", {}))

    def _centroid(self, edges: np.ndarray, box, frame: RouteFrame) -> float:
        """y_c: the edges' mean lateral position in the RL frame over the scale (the road's
        half width where the estimate is, unless run.yc_scale), clipped to [-1, 1]."""
        if not len(edges):
            return 0.0
        (s_est, _), = frame.to_frenet(np.array([box[:2]]))
        road = frame.section(s_est)
        scale = self.yc_scale or 0.5 * (road.edge_left - road.edge_right)
        return features.feature_centroid(frame.to_frenet(edges[:, :2])[:, 1], scale)


@dataclass(frozen=True)
class Command:
    path: ArcSpline  # what Stanley tracks, world frame
    speed: float  # [m/s] the target speed this tick
    lateral_limit: float = math.inf  # [m/s^2] the steering's bound: |speed^2 tan(steer) / wheelbase| at most


# The planner's keys the loop reads for Vanilla Stanley too (the rest only LADFN reads): a
# Stanley run's inputs do not include them (experiments.provenance), so a variant of LADFN's
# settings takes Vanilla Stanley's runs from its base instead of running them again.
STANLEY_PLANNER_KEYS = ("junction_hold",)


class Decider:
    """Vanilla Stanley: the lane path (``route.LanePlan``) at the speed of the traffic within
    ``run.traffic_radius`` going its way (the cruise speed when none is near, and within
    ``planner.junction_hold`` of a junction, where crossing and waiting traffic is no measure
    of the lane's speed and the caps below take over). LADFN: the same until
    ``planner.start_hold``, within ``planner.junction_hold`` metres of a junction and through
    it (no lane changes there; after the turn the planner sees the new road) — from earlier
    where it is in a lane that does not lead through, handed back from that lane so that its
    move to one that does is a change it yields for (``REJOIN``) — and on a road
    of one lane (no lateral choice; the MDP's roads have 2-5), else
    the planner's path, replanned every ``planner.replan_every`` seconds, with its commanded
    speeds step by step (each ``planner.step_duration``), as the MDP assumed. For both, the
    speed is capped by the path ahead's bends, through a junction and ``EXIT`` metres after
    it by the car's own bend, and by a red or yellow signal at the next stop line; when
    following the lane, also by the vehicle ahead in it (SUMO's Krauss safe speed) and,
    before a lane change the route needs, by a vehicle in the lane it moves to."""

    def __init__(self, config: RunConfig, planner, plan: LanePlan, cruise: float, length: float,
                 timing: dict) -> None:
        self.config, self.planner, self.frame, self.lanes = config, planner, plan.frame, plan
        self.cruise = cruise  # [m/s]
        self.half = 0.5 * length  # [m] the ego's half length: its front from its centre
        self.timing = timing
        self.path = plan.path
        self.speeds = np.array([cruise])  # [m/s] the plan's commanded speed per planner step
        self.plan_start, self.next_plan = 0.0, 0.0  # [s]
        self.junctions = [(sec.s0, sec.s1) for sec in self.frame.sections if sec.junction]
        # per junction: the edge before it and that edge's lanes that lead through it
        sections = self.frame.sections
        self.entries = [(sections[k - 1], sec.s1, {min(c.from_index, len(sections[k - 1].lane_centres) - 1)
                                                   for c in sec.connections})
                        for k, sec in enumerate(sections) if sec.junction and k > 0]
        self.held_to = -math.inf  # [m] once handed back early, LADFN follows the lanes through that junction
        self.s_start: float | None = None  # [m] where the estimate began on the route frame
        self.bends: list[tuple[float, float]] = []  # (t [s], curvature [1/m]) of the car's own bend, turning

    def __call__(self, t: float, seen: Estimate, car: BicycleState, traffic: tuple[VehicleBox, ...],
                 signals: dict[str, str] | None = None) -> Command:
        clock = time.perf_counter()
        pc = self.config.planner
        (s_est, y_est), = self.frame.to_frenet(np.array([seen.box[:2]]))
        if self.s_start is None:
            self.s_start = float(s_est)
        if self.planner is not None:
            self.held_to = max(self.held_to, self._rejoin_before(s_est, y_est))
        at_junction = self._near_junction(s_est, pc.junction_hold) or s_est - self.half <= self.held_to
        holding = self.planner is None or t < pc.start_hold or at_junction or \
            len(self.frame.section(s_est).lane_centres) < 2  # one lane: no lateral choice, as the MDP never saw
        replan = not holding and (t >= self.next_plan or self.path is self.lanes.path)
        around = self._around(seen, car, traffic) if holding or replan else []
        if not holding:
            if replan:
                self.path, self.speeds = self._plan(seen, car, around, s_est, y_est)
                self.plan_start, self.next_plan = t, t + pc.replan_every
            k = int((t - self.plan_start) / pc.step_duration + 1e-9)
            speed = float(self.speeds[min(k, len(self.speeds) - 1)])
        else:
            if self.path is not self.lanes.path:  # LADFN hands back: the route's lanes from the lane it is in
                self.lanes = self.lanes.rejoined(s_est, float(y_est))
            self.path = self.lanes.path
            speed = self.cruise if at_junction else self._traffic_speed(car, traffic)  # at a junction: the caps
        turning = any(s0 - self.half <= s_est <= s1 + EXIT for s0, s1 in self.junctions)  # a junction and its exit
        speed = self._capped(speed, s_est, car, around, signals or {}, holding, self._own_bend(t, car, turning))
        lap(self.timing, "planner", clock)
        return Command(self.path, speed, LATERAL_LIMIT if turning else math.inf)  # in a turn the steering bounded

    def _around(self, seen: Estimate, car: BicycleState, traffic) -> list[tuple[VehicleBox, float, float]]:
        """Each vehicle with its (X, Y) on the route frame as the sensor sees it: relative to
        the true ego, placed around the estimated one."""
        placed = planar_pose(*seen.box) @ invert(planar_pose(car.x, car.y, car.yaw))  # world seen from the estimate
        out = []
        for v in traffic:
            (sv, yv), = self.frame.to_frenet((placed @ np.array([v.x, v.y, 0.0, 1.0]))[None, :2])
            out.append((v, sv, yv))
        return out

    def _near_junction(self, s: float, hold: float) -> bool:
        return any(s0 - hold <= s + self.half and s - self.half <= s1 for s0, s1 in self.junctions)

    def _rejoin_before(self, s: float, y: float) -> float:
        """[m] the end of the junction ahead, if the car is on the edge before it in a lane
        that does not lead through it and near enough that its move to one that does must
        begin soon; else -inf."""
        for edge, end, leading in self.entries:
            if edge.s0 <= s < edge.s1:
                lane = int(np.argmin([abs(c - y) for c in edge.lane_centres]))
                if lane not in leading and s + self.half >= edge.s1 - 5.0 - change_length(edge) - REJOIN:
                    return end
                break
        return -math.inf

    def _own_bend(self, t: float, car: BicycleState, turning: bool) -> float | None:
        """[1/m] through a junction and its exit, the sharpest of the car's own bend over the
        last ``SETTLE`` seconds (None elsewhere): the wheels pass through straight in the swing
        back out of a tight turn, and the speed waits until the car has settled."""
        if not turning:
            self.bends.clear()
            return None
        self.bends = [(ts, c) for ts, c in self.bends if ts > t - SETTLE - 1e-9]
        self.bends.append((t, abs(math.tan(car.steer)) / self.config.stanley.wheelbase))
        return max(c for _, c in self.bends)

    def _capped(self, speed: float, s: float, car: BicycleState, around, signals, lane_following: bool,
                bend: float | None) -> float:
        """``speed`` [m/s] no faster than the bends ahead (near a junction also the car's own,
        ``bend``) and the next stop line at red allow, nor (when following the lane) the
        vehicle ahead in it and a vehicle beside it in the lane a lane change moves to."""
        speed = min(speed, self.lanes.speed_at(s, 2.0 * car.speed * LAG))
        if bend is not None:  # the car's own bend, at the limit
            speed = min(speed, math.sqrt(CURVE_ACCEL / max(bend, 1e-9)))
        front = s + self.half
        for stop in self.lanes.stops:
            if stop.s > front - 0.5:  # the next stop line ahead
                state = signals.get(stop.tls, "")
                # the speed controller reacts within LAG: the car covers that much before it brakes
                if 0 <= stop.link < len(state) and \
                        signal_says_stop(state[stop.link], stop.s - front - car.speed * LAG, car.speed):
                    speed = min(speed, stop_speed(stop.s - front - STOP_MARGIN - car.speed * LAG))
                break
        if lane_following:
            speed = min(speed, self._leader_speed(s, car, around), self._yield_speed(s, car, around))
        return speed

    def _yield_speed(self, s: float, car: BicycleState, around) -> float:
        """Before a lane change to a lane that leads on: able to stop short of it while a
        vehicle is beside the ego in the lane it moves to (it waits for the gap, as SUMO's
        drivers do)."""
        front = s + self.half
        # ahead, or just begun (moved sideways by less than a tenth of the change: it may still wait)
        change = next((c for c in self.lanes.changes if c.begin - 40.0 <= front <= c.begin + 0.2 * (c.end - c.begin)),
                      None)
        if change is None:
            return math.inf
        for v, sv, yv in around:
            closing = max(v.speed - car.speed, 0.0) * 3.0 if sv < s else 0.0  # a faster one coming from behind
            if abs(yv - change.after) < 0.5 * (v.width + 1.9) and \
                    -closing - 6.0 < sv - s + 0.5 * v.length + self.half and sv - s - 0.5 * v.length - self.half < 6.0:
                return stop_speed(change.begin - front - STOP_MARGIN) if front <= change.begin else 0.0
        return math.inf

    def _leader_speed(self, s: float, car: BicycleState, around) -> float:
        """Krauss's safe speed (SUMO's default driver) behind the nearest vehicle ahead in the lane."""
        best = math.inf
        for v, sv, yv in around:
            gap = sv - 0.5 * v.length - (s + self.half) - MIN_GAP
            lane = float(np.interp(sv, self.lanes.along, self.lanes.offsets))
            if -MIN_GAP < gap < 60.0 and abs(yv - lane) < 0.5 * (v.width + 1.9) + 0.2:
                tau = 1.0  # [s] Krauss's reaction time; 4.5 m/s^2 its braking
                best = min(best, v.speed + (gap - v.speed * tau) / ((car.speed + v.speed) / 9.0 + tau))
        return max(best, 0.0)

    def _traffic_speed(self, car: BicycleState, traffic: tuple[VehicleBox, ...]) -> float:
        """The mean speed of the vehicles within ``run.traffic_radius`` going the ego's way
        (within 45 degrees of its heading: not the crossing traffic of a junction)."""
        near = [v.speed for v in traffic if math.hypot(v.x - car.x, v.y - car.y) <= self.config.run.traffic_radius
                and math.cos(v.yaw - car.yaw) > SAME_WAY]
        return float(np.mean(near)) if near else self.cruise

    def _plan(self, seen: Estimate, car: BicycleState, around, x_e: float, y_e: float) -> tuple[ArcSpline, np.ndarray]:
        """The planner's path, on the estimated pose (at ``x_e``, ``y_e`` on the route frame),
        and its commanded speeds [m/s] per planner step; traffic as the sensor sees it
        (``around``), with its boxes' sizes; the ego's speed its own (wheel odometry), as the
        speed controller uses it."""
        frame, pc = self.frame, self.config.planner
        section = frame.section(x_e)
        cars = [(xv - x_e, yv, v.speed * pc.step_duration, v.length, v.width) for v, xv, yv in around
                if abs(xv - x_e) < 60.0]
        edge_left, edge_right = shown_edges(section, pc, x_e - self.s_start)
        state = PlannerState(0.0, float(y_e), float(seen.y_c), edge_left, edge_right,
                             np.array(cars, dtype=float).reshape(-1, 5), car.speed * pc.step_duration)
        plan = self.planner.plan(state)
        waypoints = trackable_waypoints(plan.waypoints, self.planner.smoothing, pc.max_lateral_slope)
        world = frame.to_world(np.column_stack([waypoints[:, 0] + x_e, waypoints[:, 1]]))
        world[0] = seen.box[:2]
        return ArcSpline(world), plan.speeds


def shown_edges(section: RoadSection, pc: PlannerConfig, driven: float) -> tuple[float, float]:
    """The road edges (Y, left and right) the planner is shown ``driven`` metres after the
    start: each ``planner.edge_clearance`` nearer, the clearance grown by
    ``planner.edge_clearance_growth`` a metre driven — room for the estimate's lateral error,
    which odometry only accumulates — but never to less than one lane's width of road between
    them."""
    width = section.edge_left - section.edge_right
    grown = pc.edge_clearance + pc.edge_clearance_growth * max(0.0, driven)
    clearance = min(grown, max(pc.edge_clearance, 0.5 * (width - width / len(section.lane_centres))))
    return section.edge_left - clearance, section.edge_right + clearance


class Actuator:
    """Stanley on the estimated pose (its forward-only target restarts on a new path), the
    speed controller on the car's own speed, the bicycle with the steering rate limit; in a
    turn (``Command.lateral_limit``) the wheels' angle no more than the lateral acceleration
    allows at this speed, as the tyres' grip and a driver's comfort bound it."""

    def __init__(self, config: RunConfig, dt: float, timing: dict) -> None:
        self.stanley = StanleyController(config.stanley)
        self.speed, self.car = config.speed, config.stanley
        self.dt = dt  # [s]
        self.timing = timing
        self._path: ArcSpline | None = None

    def __call__(self, command: Command, seen: Estimate, car: BicycleState) -> BicycleState:
        clock = time.perf_counter()
        if self._path is not None and command.path is not self._path:
            self.stanley.reset(_nearest(command.path, seen.box[:2]))
        self._path = command.path
        steer = self.stanley.steer(*seen.box, car.speed, command.path)
        accel = speed_command(self.speed, car.speed, command.speed)
        if command.lateral_limit < math.inf:  # the bicycle's |speed x yaw rate| <= speed^2 tan(steer) / wheelbase
            fastest = max(car.speed, car.speed + accel * self.dt, 1.0)  # [m/s] this step's fastest
            bound = math.atan(command.lateral_limit * self.car.wheelbase / fastest ** 2)
            steer = min(max(steer, -bound), bound)
        car = bicycle_step(car, steer, accel, self.dt, self.car.wheelbase, self.car.max_steer_rate)
        lap(self.timing, "control", clock)
        return car


def _nearest(path: ArcSpline, xy) -> float:
    """0 for a path that starts at ``xy`` (a plan's), else the arc length of its knot nearest
    to ``xy`` (the lane path, taken up again after a plan)."""
    knots = path.position(path.s)
    distance = np.hypot(knots[:, 0] - xy[0], knots[:, 1] - xy[1])
    return 0.0 if distance[0] < 1.0 else float(path.s[int(np.argmin(distance))])
