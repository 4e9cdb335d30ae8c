"""The one adapter that owns SUMO (through libsumo, in this process).

libsumo runs one simulation per process, so at most one ``SumoBridge`` may be open at a
time; parallel runs use worker processes. Traffic is driven by SUMO (car following,
lane changes); the ego is a SUMO vehicle too, so traffic reacts to it, but it is placed
every tick from our bicycle model with ``moveToXY(keepRoute=2)`` and all of SUMO's
safety checks off. SUMO's collision handling is disabled and jams never teleport: we
judge collisions ourselves on the true poses.
"""

from __future__ import annotations

from dataclasses import dataclass

import libsumo
from pydantic import BaseModel, ConfigDict, Field, model_validator

from ladfn_sumo.errors import LadfnError, ScenarioError
from ladfn_sumo.simulation.scenario import Scenario
from ladfn_sumo.simulation.vehicles import (
    VehicleBox,
    centre_from_front,
    front_from_centre,
    sumo_angle_from_yaw,
    yaw_from_sumo_angle,
)

_open_bridge: "SumoBridge | None" = None


class SumoConfig(BaseModel):
    model_config = ConfigDict(extra="forbid")

    step_length: float = Field(0.1, gt=0.0, le=1.0)  # [s]; one tick, one LIDAR sweep
    max_insert_wait: float = Field(30.0, gt=0.0)  # [s] simulated wait for the ego to depart
    warnings: bool = False  # SUMO's own warnings on stderr (emergency braking etc.)
    # [s] how long the traffic's lane changes take (SUMO's --lanechange.duration): a van takes seconds to cross
    # a lane; 0: SUMO's own default, a whole lane in one step (docs/regime.md: what that did to the estimate)
    lane_change_duration: float = Field(3.0, ge=0.0, le=10.0)
    extra_args: list[str] = []  # appended to SUMO's command line

    @model_validator(mode="after")
    def _one_lane_change_duration(self) -> "SumoConfig":
        if "lane_change_duration" in self.model_fields_set and "--lanechange.duration" in self.extra_args:
            raise ValueError("lane_change_duration and --lanechange.duration in extra_args: give one of them")
        return self


@dataclass(frozen=True)
class StepEvents:
    """What SUMO did on its own during the last step, to report rather than crash on."""

    teleported: tuple[str, ...]
    ego_removed: bool


class SumoBridge:
    """Starts a scenario, advances it one tick at a time, reads and places vehicles."""

    def __init__(self, scenario: Scenario, config: SumoConfig, seed: int) -> None:
        self.scenario = scenario
        self.config = config
        self.seed = seed
        self._dimensions: dict[str, tuple[float, float, float]] = {}
        self._running = False

    def command(self) -> list[str]:
        cmd = [
            "sumo", "-c", str(self.scenario.config_path),
            "--seed", str(self.seed),
            "--step-length", str(self.config.step_length),
            "--collision.action", "none",
            "--time-to-teleport", "-1",
            "--no-step-log", "true",
            "--duration-log.disable", "true",
            "--xml-validation", "never",
        ]
        if not self.config.warnings:
            cmd += ["--no-warnings", "true"]
        if self.config.lane_change_duration > 0 and "--lanechange.duration" not in self.config.extra_args:
            cmd += ["--lanechange.duration", f"{self.config.lane_change_duration:g}"]
        return cmd + list(self.config.extra_args)

    def start(self) -> None:
        global _open_bridge
        if _open_bridge is not None:
            raise LadfnError(
                "a SUMO simulation is already open in this process (libsumo runs one); "
                "close it first or use a worker process"
            )
        try:
            libsumo.start(self.command())
        except libsumo.TraCIException as err:
            raise ScenarioError(self.scenario.config_path, f"SUMO refused it: {err}") from None
        _open_bridge, self._running = self, True
        self._wait_for_ego()
        ego = self.scenario.ego_id
        libsumo.vehicle.setSpeedMode(ego, 0)  # no safe-speed, no braking limits
        libsumo.vehicle.setLaneChangeMode(ego, 0)  # SUMO never steers the ego

    def _wait_for_ego(self) -> None:
        ego = self.scenario.ego_id
        while ego not in libsumo.vehicle.getIDList():
            if libsumo.simulation.getTime() > self.config.max_insert_wait:
                self.close()
                raise ScenarioError(
                    self.scenario.config_path,
                    f"the ego {ego!r} was not inserted within {self.config.max_insert_wait:g} s;"
                    " check its depart time and that its departPos is free",
                )
            libsumo.simulationStep()

    @property
    def time(self) -> float:  # [s]
        return libsumo.simulation.getTime()

    def step(self) -> StepEvents:
        libsumo.simulationStep()
        return StepEvents(
            teleported=tuple(libsumo.simulation.getStartingTeleportIDList()),
            ego_removed=self.scenario.ego_id not in libsumo.vehicle.getIDList(),
        )

    def vehicles(self) -> tuple[VehicleBox, ...]:
        """Every vehicle now in the network, the ego included."""
        return tuple(self.box(vid) for vid in libsumo.vehicle.getIDList())

    def traffic(self) -> tuple[VehicleBox, ...]:
        """Every vehicle but the ego."""
        ego = self.scenario.ego_id
        return tuple(self.box(vid) for vid in libsumo.vehicle.getIDList() if vid != ego)

    def box(self, vehicle_id: str) -> VehicleBox:
        length, width, height = self._size(vehicle_id)
        fx, fy = libsumo.vehicle.getPosition(vehicle_id)
        yaw = yaw_from_sumo_angle(libsumo.vehicle.getAngle(vehicle_id))
        cx, cy = centre_from_front(fx, fy, yaw, length)
        speed = libsumo.vehicle.getSpeed(vehicle_id)
        return VehicleBox(vehicle_id, cx, cy, yaw, length, width, height, speed)

    def _size(self, vehicle_id: str) -> tuple[float, float, float]:
        if vehicle_id not in self._dimensions:
            self._dimensions[vehicle_id] = (
                libsumo.vehicle.getLength(vehicle_id),
                libsumo.vehicle.getWidth(vehicle_id),
                libsumo.vehicle.getHeight(vehicle_id),
            )
        return self._dimensions[vehicle_id]

    def signals(self, lights: tuple[str, ...]) -> dict[str, str]:
        """The state string of each traffic light (SUMO's: one letter a link, r y g G u o O)."""
        return {light: libsumo.trafficlight.getRedYellowGreenState(light) for light in lights}

    def place_ego(self, x: float, y: float, yaw: float) -> None:
        """Put the ego's box centre at (x, y) with ENU yaw for the next step.

        SUMO derives the ego's speed from the displacement, so followers see it move.
        """
        ego = self.scenario.ego_id
        length = self._size(ego)[0]
        fx, fy = front_from_centre(x, y, yaw, length)
        libsumo.vehicle.moveToXY(ego, "", -1, fx, fy, sumo_angle_from_yaw(yaw), 2)

    def close(self) -> None:
        """End the simulation; safe to call twice."""
        global _open_bridge
        if self._running:
            libsumo.close()
            self._running = False
            _open_bridge = None

    def __enter__(self) -> "SumoBridge":
        self.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
