"""The run's configuration: one pydantic model per stage, defaults = the paper's
settings, a YAML file lists only what differs, and the effective config is written next
to the results."""

from __future__ import annotations

from pathlib import Path
from typing import Literal

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from ladfn_sumo.control.stanley import StanleyConfig
from ladfn_sumo.control.vehicle import SpeedConfig
from ladfn_sumo.errors import ConfigError
from ladfn_sumo.odometry.base import OdometryConfig
from ladfn_sumo.planning.planner import PlannerConfig
from ladfn_sumo.sensor.lidar import LidarConfig
from ladfn_sumo.simulation.bridge import SumoConfig
from ladfn_sumo.world.static import WorldConfig
from ladfn_sumo.world.world import CastingConfig


class RunSettings(BaseModel):
    model_config = ConfigDict(extra="forbid")

    method: Literal["stanley", "ladfn"] = "ladfn"
    filter: bool = False  # the paper's "+F": vehicle points dropped before odometry
    seed: int = 0
    # [m] the lateral centroid that maps to y_c = +-1; None: the road's half width where the ego is (the
    # paper: +-1 "towards the end of the road"; the MDP scales the ego's y between the same edges)
    yc_scale: float | None = Field(None, gt=0.0)
    traffic_radius: float = Field(20.0, gt=0.0)  # [m] Stanley matches the speed of traffic this near
    timeout: float | None = Field(None, gt=0.0)  # [s] default: run length / 2 m/s + 30 s
    goal_margin: float = Field(40.0, ge=0.0)  # [m] route needed beyond the goal


class RunConfig(BaseModel):
    model_config = ConfigDict(extra="forbid")

    run: RunSettings = RunSettings()
    sumo: SumoConfig = SumoConfig()
    world: WorldConfig = WorldConfig()
    casting: CastingConfig = CastingConfig()
    lidar: LidarConfig = LidarConfig()
    odometry: OdometryConfig = OdometryConfig()
    planner: PlannerConfig = PlannerConfig()
    stanley: StanleyConfig = StanleyConfig()
    speed: SpeedConfig = SpeedConfig()


def load_config(path: Path | None, overrides: dict | None = None) -> RunConfig:
    """Defaults, updated by a YAML file, updated by ``overrides`` (nested dicts)."""
    data: dict = {}
    if path is not None:
        path = Path(path)
        if not path.is_file():
            raise ConfigError(f"{path}: config file not found")
        try:
            data = yaml.safe_load(path.read_text()) or {}
        except yaml.YAMLError as err:
            raise ConfigError(f"{path}: not valid YAML ({str(err).splitlines()[0]})") from None
        if not isinstance(data, dict):
            raise ConfigError(f"{path}: expected a mapping of sections (run, lidar, odometry, ...)")
    for section, values in (overrides or {}).items():
        data.setdefault(section, {}).update(values)
    try:
        return RunConfig(**data)
    except ValidationError as err:
        first = err.errors()[0]
        where = ".".join(str(p) for p in first["loc"])
        source = f"{path}: " if path is not None else ""
        raise ConfigError(f"{source}{where}: {first['msg']}") from None


def dump_config(config: RunConfig) -> str:
    return yaml.safe_dump(config.model_dump(mode="json"), sort_keys=False)
