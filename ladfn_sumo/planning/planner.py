"""The runtime planner: unroll the PPO policy n steps through the same abstraction it
was trained on (its MDP variant's dynamics, traffic at constant speed, ``y_c`` held) and
return the plan: the waypoints (the ego's positions the MDP predicts, step by step) and
the speed each step commands (a_x / step_duration), which the loop follows in turn.

``policy`` chooses who acts: ``ppo`` (the model), or, for comparison in the closed loop,
the MDP's ``greedy`` one-step lookahead or ``keep-lane`` (``evaluate``), which need no
model. A model trained on the other MDP variant than ``variant`` is refused.

Deterministic actions; a model trained with the safety mask (MaskablePPO, see
``training``) gets the same mask here, with the distances it was trained with. The
shipped model (package data) is loaded by default; its card (``ladfn_ppo.json``) names
the environment settings it was trained with, and the planner refuses a configuration
that disagrees with them.
"""

from __future__ import annotations

import json
import zipfile
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from ladfn_sumo.errors import ConfigError, held_signals
from ladfn_sumo.planning import mdp
from ladfn_sumo.planning.evaluate import act, greedy_action, keep_lane_action
from ladfn_sumo.planning.mdp import Dynamics, PlannerState
from ladfn_sumo.planning.observation import EPISODE_STEPS, encode, observation_size

DEFAULT_MODEL = Path(__file__).resolve().parent / "models" / "ladfn_ppo.zip"  # the vehicle MDP's
PAPER_MODEL = DEFAULT_MODEL.with_name("ladfn_ppo_paper.zip")  # the paper MDP's


class PlannerConfig(BaseModel):
    model_config = ConfigDict(extra="forbid")

    model: Path | None = None  # None: the shipped model
    variant: Literal["paper", "vehicle"] = "vehicle"  # the MDP the model was trained on (planning.mdp)
    policy: Literal["ppo", "greedy", "keep-lane"] = "ppo"  # who acts: the model, or a baseline of the MDP
    horizon: int = Field(10, ge=1)  # n, steps unrolled per plan (the training episode length)
    replan_every: float = Field(1.0, gt=0.0)  # [s] receding horizon
    slots: int = Field(2, ge=0)  # traffic slots, as trained
    step_duration: float = Field(0.4, gt=0.0)  # [s] one planner step, as trained
    cruise_speed: float = Field(8.0, gt=0.0)  # [m/s], as trained
    # The loop follows the waypoints through control.spline.trackable_waypoints:
    # lam of the smoothing spline of Y over X (0: as planned). 10 for both variants: single vehicle plans
    # hardly need it (it shifts them 0.18 m at the 95th percentile), but replanning every second on a noisy
    # estimate does (unsmoothed, scene 2 seed 1 turned at 73-95 deg/s and failed; docs/closed-loop.md)
    smoothing: float = Field(10.0, ge=0.0)
    max_lateral_slope: float = Field(0.2, gt=0.0)  # [m sideways per m forward] (1.6 m/s at 8 m/s)
    # [m] the loop shows the planner each road edge this much nearer: room for the estimate's error, which
    # the MDP's 1 m edge margin (the true centre) does not leave (docs/closed-loop.md)
    edge_clearance: float = Field(0.5, ge=0.0)
    # [m per m] the clearance grows with the distance driven since the start, as odometry's lateral error does
    # (it only accumulates: no fix ever takes it back); 0: fixed. E.g. 0.0035: loam's drift at the lane centre
    # with far facades in the open-loop calibration (0.34 %, docs/odometry.md row h), for long runs (docs/regime.md)
    edge_clearance_growth: float = Field(0.0, ge=0.0, le=0.1)
    # a masked model's shield: only actions after which braking for this many steps stays clear (mdp.safe_actions)
    stop_steps: int = Field(4, ge=0)
    # [s] the start ramp, driven as Vanilla Stanley drives (its lane, the traffic's speed) before the first
    # plan: a lane change while accelerating from rest costs the estimator heading it never regains, and
    # outpacing unfiltered vans from rest costs it metres (docs/closed-loop.md). 0: plan from the start
    start_hold: float = Field(4.0, ge=0.0)
    # [m] before a junction, and through it, LADFN follows the route's lane as Vanilla Stanley does: no lane
    # change there (its plans take 20-25 m), and the lane is one that leads on: from a lane that does not, it is
    # handed back earlier, its move a change it yields for (loop.stages.REJOIN; docs/closed-loop.md, Junctions)
    junction_hold: float = Field(30.0, ge=0.0)


@dataclass(frozen=True)
class Plan:
    waypoints: np.ndarray  # (n + 1, 2) X, Y in the RL frame, the ego's position first
    speeds: np.ndarray  # (n,) [m/s] the speed step k commands (a_x / step_duration)


class Planner:
    def __init__(self, config: PlannerConfig) -> None:
        self.config = config
        self.model = None
        trained: dict = {}
        if config.policy == "ppo":
            path = Path(config.model or (PAPER_MODEL if config.variant == "paper" else DEFAULT_MODEL))
            if not path.is_file():
                raise ConfigError(f"{path}: planner model not found; train one with python tools/train_planner.py")
            trained = self._check_card(path.with_suffix(".json"))
            with held_signals():  # torch and SB3, only where a model is loaded; errors.held_signals
                from ladfn_sumo.planning.training import load_model

            try:
                self.model = load_model(path)
            except (zipfile.BadZipFile, KeyError, ValueError) as error:
                raise ConfigError(f"{path}: not a stable-baselines3 model file ({error}); "
                                  "train one with python tools/train_planner.py") from None
            expected = observation_size(config.slots, config.variant)
            if self.model.observation_space.shape != (expected,):
                raise ConfigError(f"{path}: the model observes {self.model.observation_space.shape[0]} values, this "
                                  f"planner gives {expected} ({config.slots} traffic slots, the {config.variant} MDP); "
                                  "retrain it with python tools/train_planner.py")
        # [steps] the training episode, for the elapsed-steps input
        self.duration = int(trained.get("duration", EPISODE_STEPS))
        self.reward_config = mdp.reward_config(config.variant, trained.get("reward", {}))  # the mask's, the baselines''
        self.dynamics = Dynamics(variant=config.variant, step_duration=config.step_duration,
                                 **trained.get("dynamics", {}))
        self.cruise = config.cruise_speed * config.step_duration  # [m/step]

    @property
    def smoothing(self) -> float:
        """The lam the loop smooths this planner's waypoints with (``PlannerConfig.smoothing``)."""
        return self.config.smoothing

    @property
    def masked(self) -> bool:
        """Whether the model was trained with the safety mask (it then acts with it)."""
        from sb3_contrib import MaskablePPO

        return isinstance(self.model, MaskablePPO)

    def _check_card(self, card_path: Path) -> dict:
        """The environment settings the model was trained with ({} without a card)."""
        if not card_path.is_file():
            return {}
        trained = json.loads(card_path.read_text())["config"].get("env_config", {})
        variant = model_variant(card_path)
        if variant != self.config.variant:
            raise ConfigError(f"{card_path}: the model was trained on the {variant} MDP, not the {self.config.variant} "
                              f"one; set planner.variant: {variant} or train one with python tools/train_planner.py")
        for key, ours in (("step_duration", self.config.step_duration), ("cruise_speed", self.config.cruise_speed)):
            if key in trained and abs(trained[key] - ours) > 1e-9:
                raise ConfigError(f"{card_path}: the model was trained with {key}={trained[key]}, not {ours}")
        return trained

    def action(self, state: PlannerState, k: int = 0) -> int:
        """The policy's action at step k of a plan."""
        if self.config.policy == "greedy":
            return greedy_action(state, self.reward_config, self.cruise, self.dynamics)
        if self.config.policy == "keep-lane":
            return keep_lane_action(state, self.reward_config, self.cruise)
        obs = encode(state, self.config.slots, k, self.duration, self.config.variant)
        return act(self.model, obs, state, self.reward_config, self.dynamics, self.config.stop_steps)

    def plan(self, state: PlannerState, n: int | None = None) -> Plan:
        """The next n steps (default ``horizon``) from ``state``."""
        points, speeds = [(state.x_e, state.y_e)], []
        for k in range(n or self.config.horizon):
            a = self.action(state, k)
            speeds.append(mdp.ACTIONS[a][0] / self.config.step_duration)
            state = mdp.transition(state, a, self.dynamics)
            points.append((state.x_e, state.y_e))
        return Plan(np.asarray(points), np.asarray(speeds))


def model_variant(path: Path) -> str:
    """The MDP variant a model was trained on, from its card (no card, or a card from before
    the variants: ``paper``)."""
    card = Path(path).with_suffix(".json")
    if not card.is_file():
        return "paper"
    data = json.loads(card.read_text())
    return data.get("variant", data.get("config", {}).get("env_config", {}).get("variant", "paper"))
