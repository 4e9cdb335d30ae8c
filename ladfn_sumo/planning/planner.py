"""The runtime planner: unroll the PPO policy n steps through the same abstraction it
was trained on (traffic at constant speed, ``y_c`` held) and return the waypoints.

Deterministic actions; a model trained with the safety mask (MaskablePPO, see
``training``) gets the same mask here, with the distances it was trained with. The
shipped model (package data) is loaded by default; its card (``ladfn_ppo.json``) names
the environment settings it was trained with, and the planner refuses a configuration
that disagrees with them.
"""

from __future__ import annotations

import json
import zipfile
from pathlib import Path

import numpy as np
from pydantic import BaseModel, ConfigDict, Field
from sb3_contrib import MaskablePPO

from ladfn_sumo.errors import ConfigError
from ladfn_sumo.planning import mdp
from ladfn_sumo.planning.observation import EPISODE_STEPS, encode, observation_size
from ladfn_sumo.planning.evaluate import act
from ladfn_sumo.planning.mdp import PlannerState, RewardConfig
from ladfn_sumo.planning.training import load_model

DEFAULT_MODEL = Path(__file__).resolve().parent / "models" / "ladfn_ppo.zip"


class PlannerConfig(BaseModel):
    model_config = ConfigDict(extra="forbid")

    model: Path | None = None  # None: the shipped model
    horizon: int = Field(10, ge=1)  # n, steps unrolled per plan (the training episode length)
    replan_every: float = Field(1.0, gt=0.0)  # [s] receding horizon
    slots: int = Field(2, ge=0)  # traffic slots, as trained
    step_duration: float = Field(0.4, gt=0.0)  # [s] one planner step, as trained
    cruise_speed: float = Field(8.0, gt=0.0)  # [m/s], as trained
    # The loop follows the waypoints through control.spline.trackable_waypoints:
    smoothing: float = Field(10.0, ge=0.0)  # lam of the smoothing spline of Y over X; 0: as planned
    max_lateral_slope: float = Field(0.2, gt=0.0)  # [m sideways per m forward] (1.6 m/s at 8 m/s)


class Planner:
    def __init__(self, config: PlannerConfig) -> None:
        path = Path(config.model or DEFAULT_MODEL)
        if not path.is_file():
            raise ConfigError(f"{path}: planner model not found; train one with python tools/train_planner.py")
        self.config = config
        trained = self._check_card(path.with_suffix(".json"))
        # [steps] the training episode, for the elapsed-steps input
        self.duration = int(trained.get("duration", EPISODE_STEPS))
        self.reward_config = RewardConfig(**trained.get("reward", {}))  # the safety mask's distances
        try:
            self.model = load_model(path)
        except (zipfile.BadZipFile, KeyError, ValueError) as error:
            raise ConfigError(f"{path}: not a stable-baselines3 model file ({error}); "
                              "train one with python tools/train_planner.py") from None
        expected = observation_size(config.slots)
        if self.model.observation_space.shape != (expected,):
            raise ConfigError(f"{path}: the model observes {self.model.observation_space.shape[0]} values, this planner "
                              f"gives {expected} ({config.slots} traffic slots); retrain it with python tools/train_planner.py")

    @property
    def masked(self) -> bool:
        """Whether the model was trained with the safety mask (it then acts with it)."""
        return isinstance(self.model, MaskablePPO)

    def _check_card(self, card_path: Path) -> dict:
        """The environment settings the model was trained with ({} without a card)."""
        if not card_path.is_file():
            return {}
        trained = json.loads(card_path.read_text())["config"].get("env_config", {})
        for key, ours in (("step_duration", self.config.step_duration), ("cruise_speed", self.config.cruise_speed)):
            if key in trained and abs(trained[key] - ours) > 1e-9:
                raise ConfigError(f"{card_path}: the model was trained with {key}={trained[key]}, not {ours}")
        return trained

    def action(self, state: PlannerState, k: int = 0) -> int:
        """The policy's action at step k of a plan."""
        return act(self.model, encode(state, self.config.slots, k, self.duration), state, self.reward_config)

    def plan(self, state: PlannerState, n: int | None = None) -> np.ndarray:
        """(n + 1, 2) waypoints (X, Y) in the RL frame, the ego's position first."""
        points = [(state.x_e, state.y_e)]
        for k in range(n or self.config.horizon):
            state = mdp.transition(state, self.action(state, k))
            points.append((state.x_e, state.y_e))
        return np.asarray(points)
