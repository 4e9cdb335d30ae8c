"""The co-simulation core: SUMO traffic + the static world + the car's sensors, one tick
at a time.

One tick is one SUMO step (0.1 s) and one LIDAR sweep. ``tick(next_pose, motion)`` places
the ego where the controllers moved it, advances SUMO (traffic reacts), syncs the vehicle
boxes into the world, moves the sprung body the sensors ride through the tick (``motion``:
the car's path over it), samples the IMU and the wheel speeds along the way and fires the sweep while the
sensor moves from the previous pose to the new one (rolling shutter). Traffic is sampled
once per tick, at its end.
"""

from __future__ import annotations

import time
from collections import defaultdict
from dataclasses import dataclass, field

import numpy as np

from ladfn_sumo.geometry import invert, planar_pose
from ladfn_sumo.sensor.body import Body, BodyConfig, BodyTrack, PlanarMotion
from ladfn_sumo.sensor.imu import Imu, ImuConfig, ImuSamples
from ladfn_sumo.sensor.lidar import Lidar, LidarConfig, Scan
from ladfn_sumo.sensor.wheels import WheelConfig, WheelSpeeds, WheelSpeedSensor
from ladfn_sumo.simulation.bridge import StepEvents, SumoBridge, SumoConfig
from ladfn_sumo.simulation.network import RoadNetwork, RouteFrame, load_network, route_frame
from ladfn_sumo.simulation.scenario import Scenario
from ladfn_sumo.simulation.vehicles import VehicleBox
from ladfn_sumo.world.parts import Layout, StaticFootprints
from ladfn_sumo.world.static import WorldConfig, build_static_scene
from ladfn_sumo.world.world import CastingConfig, World


@dataclass(frozen=True)
class Tick:
    """What one tick produced."""

    time: float  # [s] SUMO time at the end of the tick
    scan: Scan
    traffic: tuple[VehicleBox, ...]  # every vehicle but the ego, at the end of the tick
    events: StepEvents
    sensor: np.ndarray  # 4x4 the LIDAR's true world pose at the sweep's end (the sprung body's motion in it)
    imu: ImuSamples | None = None  # the tick's inertial samples (the first tick's: with the pre-roll at standstill)
    signals: dict[str, str] = field(default_factory=dict)  # the watched traffic lights' states at the tick's end
    wheels: WheelSpeeds | None = None  # the tick's wheel-speed reports


class CoSimulation:
    def __init__(
        self,
        scenario: Scenario,
        seed: int,
        world: WorldConfig | None = None,
        casting: CastingConfig | None = None,
        lidar: LidarConfig | None = None,
        sumo: SumoConfig | None = None,
        body: BodyConfig | None = None,
        imu: ImuConfig | None = None,
        wheels: WheelConfig | None = None,
    ) -> None:
        self.scenario = scenario
        self.network: RoadNetwork = load_network(scenario.net_file)
        self.static = build_static_scene(self.network, scenario.additional_files, world or WorldConfig())
        self.world = World(self.static, casting)
        self.footprints = StaticFootprints(self.static.layout.obstacles)  # what the ego can hit, built once
        self.lidar = Lidar(lidar or LidarConfig(), self.world, np.random.default_rng([seed, 1]))
        self.bridge = SumoBridge(scenario, sumo or SumoConfig(), seed)
        body, imu = body or BodyConfig(enabled=False), imu or ImuConfig(enabled=False)
        world_seed = (world or WorldConfig()).seed
        self.body = Body(body, np.random.default_rng([world_seed, 2])) if body.enabled else None  # the road's profile
        self.imu = Imu(imu, self.lidar.mount(), np.random.default_rng([seed, 3])) if imu.enabled else None
        wheels = wheels or WheelConfig(enabled=False)
        axle = invert(self.lidar.mount()) @ np.array([-0.5 * body.wheelbase, 0.0, 0.0, 1.0])  # half the wheelbase back
        self.wheels = WheelSpeedSensor(wheels, np.random.default_rng([seed, 4]), tuple(axle[:3])) \
            if wheels.enabled else None
        self._substeps = max(1, int(round(imu.rate * self.step_length))) if imu.enabled else 20
        self._clock = 0.0  # [s] the run's, 0 at the start
        self.lights: tuple[str, ...] = ()  # the traffic lights whose states each tick reports (watch)
        self.frame: RouteFrame | None = None
        self.ego_pose: tuple[float, float, float] | None = None  # x, y, yaw of the box centre
        self.timing: dict[str, float] = defaultdict(float)  # [s] spent per stage

    def start(self) -> VehicleBox:
        """Start SUMO, wait for the ego to depart; returns the ego's starting box."""
        self.bridge.start()
        ego = self.bridge.box(self.scenario.ego_id)
        route = self.scenario.ego_route or tuple(self._sumo_route())
        self.frame = route_frame(self.network, route, self.scenario.config_path)
        self.ego_pose = (ego.x, ego.y, ego.yaw)
        self._sensor = self.sensor_pose(self.ego_pose)
        self._preroll = self.imu.at_rest(self.imu.config.preroll, self.body.state.position if self.body else None) \
            if self.imu else None
        return ego

    def _sumo_route(self) -> list[str]:
        import libsumo

        return list(libsumo.vehicle.getRoute(self.scenario.ego_id))

    @property
    def layout(self) -> Layout:
        """The static world seen from above (plots; the shapes clipped off the road)."""
        return self.static.layout

    @property
    def step_length(self) -> float:
        """[s] one tick."""
        return self.bridge.config.step_length

    @property
    def mount(self) -> np.ndarray:
        """The LIDAR's pose on the ego (4x4, ego box centre frame)."""
        return self.lidar.mount()

    def sensor_pose(self, pose: tuple[float, float, float]) -> np.ndarray:
        """World pose of the LIDAR on an ego at (x, y, yaw), the body as it is now."""
        if self.body is None:
            return planar_pose(*pose) @ self.mount
        return planar_pose(*pose) @ self.body.state.pose() @ self.mount

    def tick(self, next_pose: tuple[float, float, float], motion: PlanarMotion | None = None) -> Tick:
        """Move the ego to ``next_pose`` (box centre x, y, yaw) over one tick along ``motion``
        (default: a path at constant speed and turn rate between the two poses)."""
        start = self._sensor
        clock = time.perf_counter()
        self.bridge.place_ego(*next_pose)
        events = self.bridge.step()
        traffic = self.bridge.traffic()
        signals = self.bridge.signals(self.lights) if self.lights else {}
        clock = self._lap("sumo", clock)
        self.world.set_vehicles(traffic)
        clock = self._lap("world", clock)
        motion = motion or self._motion(next_pose)
        imu = self._ride(motion) if self.body or self.imu else None
        wheels = self.wheels.sample(motion) if self.wheels else None
        self._sensor = self.sensor_pose(next_pose)
        clock = self._lap("body", clock)
        scan = self.lidar.scan(start, self._sensor)
        self._lap("lidar", clock)
        self.ego_pose = next_pose
        return Tick(self.bridge.time, scan, traffic, events, self._sensor, imu, signals, wheels)

    def watch(self, lights: set[str] | tuple[str, ...]) -> None:
        """Report these traffic lights' states with every tick."""
        self.lights = tuple(sorted(lights))

    def _motion(self, next_pose) -> PlanarMotion:
        """The default path through a tick: along the heading at the tick's mean speed."""
        dt = self.step_length
        distance = float(np.hypot(next_pose[0] - self.ego_pose[0], next_pose[1] - self.ego_pose[1]))
        return PlanarMotion.between(self.ego_pose[2], next_pose[2], distance / dt, distance / dt, 0.0, dt)

    def _ride(self, motion: PlanarMotion) -> ImuSamples | None:
        """The body through the tick and the IMU's samples along it."""
        dt = self.step_length
        track = self.body.advance(motion, self._substeps) if self.body else \
            BodyTrack.still(dt * np.arange(1, self._substeps + 1) / self._substeps)
        samples = self.imu.sample(self._clock, motion, track) if self.imu else None
        self._clock += dt
        if samples is not None and self._preroll is not None:
            samples, self._preroll = ImuSamples.join([self._preroll, samples]), None
        return samples

    def _lap(self, stage: str, since: float) -> float:
        now = time.perf_counter()
        self.timing[stage] += now - since
        return now

    def close(self) -> None:
        self.bridge.close()

    def __enter__(self) -> "CoSimulation":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
