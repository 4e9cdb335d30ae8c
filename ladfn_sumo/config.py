"""The run's configuration: one pydantic model per stage, defaults = the paper's
settings, a YAML file lists only what differs, and the effective config is written next
to the results.

    python -m ladfn_sumo.config              # every key with its default, as YAML (a --config file's form)
    python -m ladfn_sumo.config --markdown   # the reference of docs/configuration.md: key, default, meaning
"""

from __future__ import annotations

import inspect
import sys
from pathlib import Path
from typing import Literal

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from ladfn_sumo.control.stanley import StanleyConfig
from ladfn_sumo.control.vehicle import SpeedConfig
from ladfn_sumo.errors import ConfigError
from ladfn_sumo.odometry.base import OdometryConfig
from ladfn_sumo.planning.planner import PlannerConfig
from ladfn_sumo.sensor.body import BodyConfig
from ladfn_sumo.sensor.imu import ImuConfig
from ladfn_sumo.sensor.lidar import LidarConfig
from ladfn_sumo.sensor.wheels import WheelConfig
from ladfn_sumo.simulation.bridge import SumoConfig
from ladfn_sumo.world.static import WorldConfig
from ladfn_sumo.world.world import CastingConfig


class RunSettings(BaseModel):
    model_config = ConfigDict(extra="forbid")

    method: Literal["stanley", "ladfn"] = "ladfn"  # stanley: Vanilla Stanley (its lane); ladfn: the PPO planner
    filter: bool = False  # the paper's "+F": vehicle points dropped before odometry
    seed: int = Field(0, ge=0)  # SUMO's and the LIDAR's randomness (not the world's: world.seed)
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
    body: BodyConfig = BodyConfig()
    imu: ImuConfig = ImuConfig()
    wheels: WheelConfig = WheelConfig()
    odometry: OdometryConfig = OdometryConfig()
    planner: PlannerConfig = PlannerConfig()
    stanley: StanleyConfig = StanleyConfig()
    speed: SpeedConfig = SpeedConfig()


def load_config(path: Path | None, overrides: dict | None = None) -> RunConfig:
    """Defaults, updated by a YAML file, updated by ``overrides`` (nested dicts, merged key by key)."""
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
    data = layered(data, overrides or {})
    try:
        return RunConfig(**data)
    except ValidationError as err:
        first = err.errors()[0]
        where = ".".join(str(p) for p in first["loc"])
        source = f"{path}: " if path is not None else ""
        raise ConfigError(f"{source}{where}: {first['msg']}") from None


def layered(under: dict, over: dict) -> dict:
    """``over`` on top of ``under``, nested sections merged key by key: ``--odometry loam``
    (``odometry.loam.imu``) on top of a file's ``odometry.loam.graph`` keeps the graph's settings."""
    out = dict(under)
    for key, value in over.items():
        out[key] = layered(out[key], value) if isinstance(value, dict) and isinstance(out.get(key), dict) else value
    return out


def dump_config(config: RunConfig) -> str:
    return yaml.safe_dump(config.model_dump(mode="json"), sort_keys=False)


def reference(model: type[BaseModel] = RunConfig, prefix: str = "") -> list[tuple[str, str, str]]:
    """(key, default, meaning) of every setting, the meaning read from the comment on (or
    above) the field's line in its model's source: one place to document a key."""
    comments = _field_comments(model)
    rows = []
    for name, field in model.model_fields.items():
        key = f"{prefix}{name}"
        default = field.default
        if isinstance(default, BaseModel):
            rows += reference(type(default), key + ".")
            continue
        flow = yaml.safe_dump(default, default_flow_style=True)
        shown = "null" if default is None else flow.strip().removesuffix("...").strip()
        rows.append((key, shown, comments.get(name, "")))
    return rows


def _field_comments(model: type[BaseModel]) -> dict[str, str]:
    lines, out, above = inspect.getsource(model).splitlines(), {}, []
    for line in lines[1:]:
        text = line.strip()
        if text.startswith("#"):
            above.append(text.lstrip("# "))
            continue
        name, colon, rest = text.partition(":")
        if colon and name.isidentifier() and name in model.model_fields:
            trailing = rest.split("  # ", 1)[1] if "  # " in rest else ""
            out[name] = " ".join(above + [trailing]).strip()
        above = []
    return out


def reference_markdown() -> str:
    rows = reference()
    lines = ["| key | default | meaning |", "|---|---|---|"]
    lines += [f"| `{key}` | `{default}` | {meaning.replace('|', '/')} |" for key, default, meaning in rows]
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    print(reference_markdown() if "--markdown" in sys.argv[1:] else dump_config(RunConfig()), end="")
