"""The LADFN waypoint MDP of the paper (§V), as pure functions on a small state.

Everything is in the RL frame: X along the road from the planning origin, Y lateral,
left positive, in metres. One planner step lasts ``step_duration`` seconds (0.4 s):
an action is the next waypoint (a_x, a_y) in the ego's frame, so a_x is also the
ego's speed in metres per step (a_x = 3 m is 7.5 m/s), and traffic speeds enter the
reward in the same unit, metres per step. Traffic drives at constant speed and keeps
its lane during an episode, and ``y_c`` is constant (as in the paper).

Reward, R = P T + (1 - P) F + G (paper eq. 2-4), with P the OR of the per-vehicle
proximity flags p_i (within ``proximity`` metres of the ego *before* the action):

- F = K1 y_c^O yhat_e - K2 (1 - |y_c^O|) |a_y|, with yhat_e the ego's lateral position
  after the action scaled to [-1, 1] between the drivable limits. Both y_c and y_e are
  left positive here (the paper draws right positive); F only needs them to agree.
- T = sum_i p_i [K3 |a_x - v_i| + K4 (|y_i' - y_e'| - |y_i - y_e|)]: reward for a speed
  unlike the nearby traffic's and for opening the lateral gap.
- G = progress - penalties: ``progress`` x (a_x / a_ref, less the excess over a_ref, so
  a_ref = the cruise speed in m/step earns most), minus ``collision_penalty`` (any
  vehicle closer than ``collision_distance``) or ``departure_penalty`` (the ego's centre
  closer than ``edge_margin`` to a road edge); both end the episode.

Constants and why (``RewardConfig``): K1 = 1 makes a feature-side position worth as much
as a full step of progress; K2 = 0.5 makes a 2 m sidestep with features on both sides
cost as much; O = 3 keeps F near 0 unless the features are clearly on one side (|y_c|
> 0.5); K3 = 0.2 per m/step and K4 = 0.5 per metre make leaving a vehicle's 10 m
neighbourhood worth a step of progress over 2-3 steps; the penalties (5) outweigh any
10-step gain from F, so safety comes first.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

A_X = (1.0, 2.0, 3.0, 5.0)  # [m] forward waypoint offsets (paper)
A_Y = (-2.0, -1.0, 0.0, 1.0, 2.0)  # [m] lateral waypoint offsets (paper)
ACTIONS = tuple((ax, ay) for ax in A_X for ay in A_Y)  # 20 discrete actions


class RewardConfig(BaseModel):
    model_config = ConfigDict(extra="forbid")

    K1: float = 1.0  # feature proximity
    K2: float = 0.5  # lateral motion when features are on both sides
    K3: float = 0.2  # per m/step of speed difference to nearby traffic
    K4: float = 0.5  # per metre of lateral gap opened to nearby traffic
    O: int = Field(3, ge=1)  # odd power of y_c
    progress: float = 1.0  # reward of one step at the cruise speed
    collision_penalty: float = 5.0
    departure_penalty: float = 5.0
    proximity: float = Field(10.0, gt=0.0)  # [m] traffic-proximity radius (p_i)
    collision_distance: float = Field(3.0, gt=0.0)  # [m]
    edge_margin: float = Field(1.0, ge=0.0)  # [m] the ego's centre stays this far inside the edges

    def model_post_init(self, _) -> None:
        if self.O % 2 == 0:
            raise ValueError(f"O must be odd (got {self.O}) so y_c^O keeps the side")


@dataclass(frozen=True)
class PlannerState:
    """The paper's state in the RL frame (metres, metres per step)."""

    x_e: float
    y_e: float
    y_c: float  # [-1, 1], + = features on the left
    edge_l: float  # Y of the left road edge (> 0)
    edge_r: float  # Y of the right road edge (< 0)
    traffic: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))  # (n, 3): x, y, v [m/step]


@dataclass(frozen=True)
class Outcome:
    state: PlannerState
    rewards: dict[str, float]
    collided: bool
    departed: bool

    @property
    def reward(self) -> float:
        return float(sum(self.rewards.values()))


def transition(state: PlannerState, action: int) -> PlannerState:
    """One planner step: the ego jumps to its waypoint, traffic keeps its speed."""
    ax, ay = ACTIONS[action]
    return replace(state, x_e=state.x_e + ax, y_e=state.y_e + ay, traffic=_advance(state.traffic))


def step(state: PlannerState, action: int, config: RewardConfig, cruise: float) -> Outcome:
    """Transition and reward of one step; ``cruise`` is the reference speed a_ref [m/step]."""
    nxt = transition(state, action)
    collided = bool(_collides(np.asarray(nxt.x_e), np.asarray(nxt.y_e), nxt.traffic, config))
    departed = not bool(_on_road(nxt, nxt.y_e, config))
    return Outcome(nxt, reward_terms(state, nxt, action, config, cruise, collided, departed), collided, departed)


def safe_actions(state: PlannerState, config: RewardConfig) -> np.ndarray:
    """(20,) bool: the actions whose next step neither collides nor leaves the road (all of
    them when none does), the same tests as ``step``'s, for every action at once."""
    moves = np.asarray(ACTIONS)
    x, y = state.x_e + moves[:, 0], state.y_e + moves[:, 1]
    safe = _on_road(state, y, config) & ~_collides(x, y, _advance(state.traffic), config)
    return safe if safe.any() else np.ones(len(ACTIONS), dtype=bool)


def reward_terms(before: PlannerState, after: PlannerState, action: int, config: RewardConfig,
                 cruise: float, collided: bool, departed: bool) -> dict[str, float]:
    ax, ay = ACTIONS[action]
    near = _distances(before) <= config.proximity  # p_i
    proximity = bool(near.any())  # P
    f = feature_reward(after, ay, config)
    t = traffic_reward(before, after, ax, near, config)
    return {
        "feature": 0.0 if proximity else f,
        "traffic": t if proximity else 0.0,
        "progress": config.progress * (min(ax, cruise) - max(0.0, ax - cruise)) / cruise,
        "collision": -config.collision_penalty if collided else 0.0,
        "departure": -config.departure_penalty if departed else 0.0,
    }


def feature_reward(after: PlannerState, ay: float, config: RewardConfig) -> float:
    """F of the paper: K1 y_c^O yhat_e - K2 (1 - |y_c^O|) |a_y|."""
    y_min, y_max = after.edge_r + config.edge_margin, after.edge_l - config.edge_margin
    y_hat = 2.0 * (after.y_e - y_min) / (y_max - y_min) - 1.0
    yc = after.y_c ** config.O
    return config.K1 * yc * y_hat - config.K2 * (1.0 - abs(yc)) * abs(ay)


def traffic_reward(before: PlannerState, after: PlannerState, ax: float, near: np.ndarray, config: RewardConfig) -> float:
    """T of the paper: sum_i p_i [K3 |a_x - v_i| + K4 (|y_i' - y_e'| - |y_i - y_e|)]."""
    if not near.any():
        return 0.0
    speed = np.abs(ax - before.traffic[near, 2])
    gap = np.abs(after.traffic[near, 1] - after.y_e) - np.abs(before.traffic[near, 1] - before.y_e)
    return float(np.sum(config.K3 * speed + config.K4 * gap))


def _advance(traffic: np.ndarray) -> np.ndarray:
    """Traffic one step on: each vehicle moves its speed along X and keeps its lane."""
    moved = traffic.copy()
    moved[:, 0] += moved[:, 2]
    return moved


def _collides(x: np.ndarray, y: np.ndarray, traffic: np.ndarray, config: RewardConfig) -> np.ndarray:
    """Whether ego position(s) (x, y) come closer than ``collision_distance`` to any vehicle."""
    gaps = np.hypot(x[..., None] - traffic[:, 0], y[..., None] - traffic[:, 1])
    return (gaps < config.collision_distance).any(axis=-1)


def _on_road(state: PlannerState, y, config: RewardConfig):
    """Whether lateral position(s) y keep the ego's centre ``edge_margin`` inside the edges."""
    return (state.edge_r + config.edge_margin <= y) & (y <= state.edge_l - config.edge_margin)


def _distances(state: PlannerState) -> np.ndarray:
    return np.hypot(state.traffic[:, 0] - state.x_e, state.traffic[:, 1] - state.y_e)
