"""Planner evaluation on seeded initial states: the PPO policy against three baselines.

- ``keep-lane``: a_y = 0 and the a_x closest to the speed of the traffic within the
  proximity radius (the cruise speed when none is near): Vanilla Stanley's behaviour.
- ``random``: uniform over the 20 actions.
- ``greedy``: one-step lookahead, the action with the highest immediate reward.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import gymnasium as gym
import numpy as np

from ladfn_sumo.planning import mdp
from ladfn_sumo.planning.mdp import TERMS, Dynamics, PlannerState, RewardConfig

Policy = Callable[[PlannerState, np.ndarray, "gym.Env"], int]


def keep_lane(state: PlannerState, obs, env) -> int:
    return keep_lane_action(state, env.unwrapped.reward_config, env.unwrapped.cruise)


def greedy(state: PlannerState, obs, env) -> int:
    inner = env.unwrapped
    return greedy_action(state, inner.reward_config, inner.cruise, inner.dynamics)


def keep_lane_action(state: PlannerState, config: RewardConfig, cruise: float) -> int:
    """a_y = 0 at the a_x closest to the mean speed of the traffic within the proximity
    radius (the cruise speed when none is near)."""
    near = np.hypot(state.traffic[:, 0] - state.x_e, state.traffic[:, 1] - state.y_e) <= config.proximity
    speed = float(np.mean(state.traffic[near, 2])) if near.any() else cruise
    ax = min(mdp.A_X, key=lambda a: abs(a - speed))
    return mdp.ACTIONS.index((ax, 0.0))


def greedy_action(state: PlannerState, config: RewardConfig, cruise: float, dynamics: Dynamics) -> int:
    """The action of the highest immediate reward."""
    rewards = [o.reward for o in mdp.outcomes(state, range(len(mdp.ACTIONS)), config, cruise, dynamics)]
    return int(np.argmax(rewards))


def random_policy(seed: int) -> Policy:
    rng = np.random.default_rng(seed)
    return lambda state, obs, env: int(rng.integers(len(mdp.ACTIONS)))


def act(model, obs: np.ndarray, state: PlannerState, config: RewardConfig, dynamics: Dynamics,
        stop_steps: int = 0) -> int:
    """The model's deterministic action; a MaskablePPO model sees the state's safe actions
    (``mdp.safe_actions``) and, with ``stop_steps`` > 0, only those after which it can still
    brake clear (``mdp.stoppable``): its preferred action is checked, and masked out and the
    next asked for while it fails (the same choice as masking every failing action first,
    at a fraction of the cost); when none passes, it brakes if that step is safe, and
    otherwise the one-step mask alone decides.
    Evaluation and the runtime planner both act through this."""
    from sb3_contrib import MaskablePPO  # imported here: the planner's configuration needs no torch

    if not isinstance(model, MaskablePPO):
        return int(model.predict(obs, deterministic=True)[0])
    mask = mdp.safe_actions(state, config, dynamics)
    first = None
    while mask.any():
        action = int(model.predict(obs, deterministic=True, action_masks=mask)[0])
        first = action if first is None else first
        if not stop_steps or mdp.stoppable(state, action, config, dynamics, stop_steps):
            return action
        mask[action] = False
    return mdp.BRAKE if mdp.safe_actions(state, config, dynamics)[mdp.BRAKE] else first


def ppo_policy(model, stop_steps: int = 0) -> Policy:
    return lambda state, obs, env: act(model, obs, state, env.unwrapped.reward_config, env.unwrapped.dynamics,
                                       stop_steps)


@dataclass(frozen=True)
class Evaluation:
    episodes: int
    success_rate: float  # no collision, no road departure
    mean_return: float
    collision_rate: float
    departure_rate: float
    terms: dict[str, float]  # mean per-episode sum of each reward term

    def as_dict(self) -> dict:
        return {"episodes": self.episodes, "success_rate": self.success_rate, "mean_return": self.mean_return,
                "collision_rate": self.collision_rate, "departure_rate": self.departure_rate, "terms": self.terms}


def evaluate(policy: Policy, episodes: int = 1000, seed: int = 0, config: dict | None = None) -> Evaluation:
    """Run ``policy`` from the initial states of seeds seed..seed+episodes-1."""
    env = gym.make("ladfn-waypoint-v0", config=config or {})
    returns, collided, departed, failed = [], 0, 0, 0
    sums = {name: 0.0 for name in TERMS}
    for k in range(episodes):
        obs, _ = env.reset(seed=seed + k)
        total, done, info = 0.0, False, {}
        while not done:
            action = policy(env.unwrapped.state, obs, env)
            obs, reward, terminated, truncated, info = env.step(action)
            total += reward
            for name in TERMS:
                sums[name] += info["rewards"][name]
            done = terminated or truncated
        returns.append(total)
        collided += info["collision"]
        departed += info["departure"]
        failed += info["collision"] or info["departure"]
    env.close()
    return Evaluation(episodes, 1.0 - failed / episodes, float(np.mean(returns)),
                      collided / episodes, departed / episodes, {n: v / episodes for n, v in sums.items()})


@dataclass(frozen=True)
class Smoothness:
    """What the loop's ``trackable_waypoints`` still has to do to a planner's plans."""

    plans: int
    reversals: float  # mean sideways reversals a plan (left then right, or back; steps of more than 5 cm)
    zigzag_share: float  # plans with at least one reversal
    moved_p95: float  # [m] 95th percentile over plans of the largest lateral shift the smoothing makes


def plan_smoothness(planner, episodes: int = 1000, seed: int = 0, smoothing: float = 10.0,
                    max_slope: float = 0.2) -> Smoothness:
    """Plan from the first state of each seeded episode of the planner's variant and compare
    each plan with its smoothed, rate-limited version (``control.spline.trackable_waypoints``)."""
    from ladfn_sumo.control.spline import trackable_waypoints

    env = gym.make("ladfn-waypoint-v0", config={"variant": planner.config.variant})
    reversals, moved = [], []
    for k in range(episodes):
        env.reset(seed=seed + k)
        path = planner.plan(env.unwrapped.state).waypoints
        steps = np.diff(path[:, 1])
        signs = np.sign(steps[np.abs(steps) > 0.05])
        reversals.append(int(np.sum(signs[1:] != signs[:-1])))
        moved.append(float(np.abs(trackable_waypoints(path, smoothing, max_slope)[:, 1] - path[:, 1]).max()))
    env.close()
    reversals = np.asarray(reversals)
    return Smoothness(episodes, float(reversals.mean()), float(np.mean(reversals > 0)), float(np.percentile(moved, 95)))
