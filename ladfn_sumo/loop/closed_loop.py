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
import time
from pathlib import Path

import numpy as np
from numba.core import event as numba_event

from ladfn_sumo.config import RunConfig
from ladfn_sumo.control.vehicle import BicycleState, step_motion
from ladfn_sumo.cosim import CoSimulation
from ladfn_sumo.errors import ScenarioError, check_interrupt
from ladfn_sumo.loop.judge import Judge
from ladfn_sumo.loop.recorder import Recorder, RunResult
from ladfn_sumo.loop.route import LanePlan, Route
from ladfn_sumo.loop.stages import Actuator, Decider, Estimate, Estimator
from ladfn_sumo.simulation.scenario import Scenario
from ladfn_sumo.simulation.vehicles import VehicleBox

SIGNAL_WAIT = 60.0  # [s] of timeout a signalled junction on the route adds (a red phase and its queue)


class ClosedLoop:
    def __init__(self, scenario: Scenario, config: RunConfig, record: Path | None = None) -> None:
        """``record``: a folder for the run's sweeps, inertial samples and true poses
        (``ladfn_sumo.recording``), moved into place when the run ends; None: none."""
        self.scenario = scenario
        self.config = config
        self.compiling = CompileClock()  # numba's compiles from here to the run's end (a first run only)
        try:
            self.sim = CoSimulation(scenario, config.run.seed, config.world, config.casting, config.lidar,
                                    config.sumo, config.body, config.imu, config.wheels)
            self.compiling.into(self.sim.timing)
            self.estimate = Estimator(config, self.sim.timing)
            self.act = Actuator(config, config.sumo.step_length, self.sim.timing)
            self.planner = None
            if config.run.method == "ladfn":
                from ladfn_sumo.planning.planner import Planner

                self.planner = Planner(config.planner)
        except BaseException:
            self.compiling.close()
            raise
        self.record, self.recording = record, None

    def run(self, progress=None) -> RunResult:
        try:
            if self.record is not None:  # its staging folder exists only while the run does
                from ladfn_sumo.odometry.kiss import kiss_config
                from ladfn_sumo.recording import Recording

                config = self.config
                meta = {"scene": self.scenario.name, "seed": config.run.seed, "method": config.run.method,
                        "filter": config.run.filter}
                kiss = kiss_config(config.odometry.kiss, config.lidar.range, config.lidar.min_range)
                self.recording = Recording(self.record, config.lidar, meta, kiss)
            result = self._run(progress)
            if self.recording is not None:
                self.recording.finish()
            return result
        finally:
            self.compiling.close()
            gc.unfreeze()
            self.sim.close()
            if self.recording is not None:
                self.recording.discard()  # nothing left once finished; all of it if the run failed

    def _run(self, progress) -> RunResult:
        sim, dt = self.sim, self.config.sumo.step_length
        box = sim.start()
        gc.collect()  # the world, the models and the modules live for the whole run: out of the
        gc.freeze()  # collector's sight, so its full passes (0.6 s a run of scene 3) scan only the run's own objects
        route = self._route(box)
        car = self.config.stanley  # its wheels turn at most max_steer_rate: the curvature changes ~ that / wheelbase
        lanes = LanePlan(sim.frame, route, route.goal + self.config.run.goal_margin, car.max_steer_rate / car.wheelbase)
        sim.watch({stop.tls for stop in lanes.stops})
        decide = Decider(self.config, self.planner, lanes, self.scenario.cruise_speed, box.length, sim.timing)
        judge = Judge(sim.frame, route.goal, route.timeout, (box.length, box.width), sim.footprints, lanes.stops)
        record = Recorder(self.config, self.scenario.name, self.scenario.ego_id, sim.frame, sim.layout, sim.timing)
        car, seen, tick, t = BicycleState(box.x, box.y, box.yaw, 0.0), Estimate.at_rest(box), None, 0.0
        while True:
            check_interrupt()  # a Ctrl-C a library swallowed (errors.check_interrupt) stops the run here
            command = decide(t, seen, car, tick.traffic if tick else (), tick.signals if tick else {})
            car, before = self.act(command, seen, car), car
            tick = sim.tick((car.x, car.y, car.yaw), step_motion(before, car, dt))
            t += dt
            seen = self.estimate(tick, sim.mount, sim.frame)
            if self.recording is not None:
                clock = time.perf_counter()
                self.recording.add(t, tick, seen.world_sensor, command.path, car, (box.length, box.width, box.height))
                sim.timing["recording"] += time.perf_counter() - clock
            record.add(t, tick, seen, car, command)
            verdict = judge(t, car, tick)
            record.judged(verdict)
            if progress is not None:
                progress(min(verdict.along - route.start, route.goal - route.start), route.goal - route.start)
            if verdict.end_reason is not None:
                return record.result(verdict, t, judge.min_gap, judge.signals, self.estimate.work())

    def _route(self, box: VehicleBox) -> Route:
        frame, margin = self.sim.frame, self.config.run.goal_margin
        s0, y0 = frame.to_frenet(np.array([[box.x, box.y]]))[0]
        run_length = self.scenario.run_length or frame.length - s0 - margin
        if s0 + run_length + margin > frame.length:
            raise ScenarioError(self.scenario.config_path, f"the ego's route is {frame.length - s0:.0f} m long from "
                                f"its start; it needs ladfn.run_length ({run_length:g} m) + {margin:g} m")
        goal = s0 + run_length
        lane = min(frame.section(s0).lane_centres, key=lambda c: abs(c - y0))
        lights = sum(1 for sec in frame.sections if sec.junction and s0 < sec.s0 < goal and
                     any(way.tls for way in sec.connections))
        timeout = (goal - s0) / 2.0 + 30.0 + SIGNAL_WAIT * lights  # a red light may hold the car
        return Route(s0, goal, lane, self.config.run.timeout or timeout)


class CompileClock(numba_event.Listener):
    """The seconds numba spends compiling kernels, outermost compiles only, into
    ``timing["compile"]`` as each ends (so the per-tick stage times hold them too). Loading a
    kernel from its cache is not a compile: only a first run on a fresh install compiles."""

    def __init__(self) -> None:
        self.timing: dict[str, float] = {"compile": 0.0}
        self.depth, self.start = 0, 0.0
        numba_event.register("numba:compile", self)
        self.listening = True

    def into(self, timing: dict[str, float]) -> None:
        """From now on into ``timing`` (a run's), with what was compiled so far."""
        timing["compile"] = timing.get("compile", 0.0) + self.timing["compile"]
        self.timing = timing

    def on_start(self, event) -> None:
        if self.depth == 0:
            self.start = time.perf_counter()
        self.depth += 1

    def on_end(self, event) -> None:
        self.depth -= 1
        if self.depth == 0:
            self.timing["compile"] = self.timing.get("compile", 0.0) + time.perf_counter() - self.start

    def close(self) -> None:
        if self.listening:
            numba_event.unregister("numba:compile", self)
            self.listening = False
