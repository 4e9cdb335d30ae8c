"""PPO training of the waypoint policy with the paper's settings (§IV-B): actor and
critic MLPs 64-64-32-32-16-16 with ReLU, batch 128, gamma 0.9999 (stable-baselines3),
and each MDP variant's recipe (``RECIPES``; ``TrainConfig.recipe``):

- ``paper``: the paper's recipe, PPO from scratch, 800 000 steps.
- ``vehicle`` (the shipped model): the safety mask and the kickstart below, then PPO for
  400 000 steps with a learning rate falling to 0. In the vehicle MDP the mask's one-step
  test is the loop's (boxes, margin, the car's speed response), so what it forbids is
  what the loop would count as a collision; from scratch, plain PPO stayed below greedy
  (98.2 % success, return 8.64 against greedy's 99.0 % and 9.06 after 800 000 steps) and
  did not fit 10 minutes, the mask alone reached 98.9 % / 8.98 in 500 000 steps, mask and
  kickstart 99.3 % / 9.24 in 400 000 (docs/planner.md).

Safety mask (``masked``, ``--mask``): sb3-contrib's MaskablePPO, PPO with invalid-action
masking: at every step the actions whose next step collides or leaves the road
(``mdp.safe_actions``, the MDP's own one-step tests) get zero probability, in training,
in evaluation and in the runtime planner alike. In the paper's MDP (the 3 m circle, an
ego that changes speed at will) it never fails and out-earns greedy (100 %, 11.34
against 10.96) but collides in the closed loop: it learns to pass traffic right at the
circle, which the loop's boxes do not forgive.

Kickstart (``pretrain_states``, ``--kickstart``): before PPO, the actor is cloned from
the greedy one-step lookahead (``evaluate.greedy``) and the critic fitted to
returns-to-go, on the states an epsilon-greedy rollout of the training distribution
visits (``pretrain``); PPO then trains with ``lr_decay``. In the paper's MDP it
improves on its teacher (11.17 against 10.96) and inherits its closeness to traffic
there: in scene 2 it ran into the back of a van 5.2 m ahead between centres, which the
3 m circle counts as clear.

Training is observed through callbacks: an evaluation callback keeps the best model on
seeded evaluation states; TensorBoard logs are written when tensorboard is installed.
"""

from __future__ import annotations

import importlib.util
import json
import time
import zipfile
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import gymnasium as gym
import numpy as np
import torch
from pydantic import BaseModel, ConfigDict, Field
from sb3_contrib import MaskablePPO
from sb3_contrib.common.maskable.callbacks import MaskableEvalCallback
from stable_baselines3 import PPO
from stable_baselines3.common.callbacks import EvalCallback
from stable_baselines3.common.env_util import make_vec_env

from ladfn_sumo.planning import mdp
from ladfn_sumo.planning.evaluate import evaluate, greedy, ppo_policy

NET = [64, 64, 32, 32, 16, 16]  # the paper's hidden layers, actor and critic
KICKSTART = {"pretrain_states": 100_000, "lr_decay": True}  # the kickstart's settings (--kickstart)
RECIPES = {  # each variant's shipped model: what differs from TrainConfig's defaults
    "paper": {"timesteps": 800_000},
    "vehicle": {"timesteps": 400_000, "masked": True, **KICKSTART},
}


class TrainConfig(BaseModel):
    model_config = ConfigDict(extra="forbid")

    variant: Literal["paper", "vehicle"] = "vehicle"  # the MDP (planning.mdp): the default is the car's
    timesteps: int = Field(800_000, ge=1)
    seed: int = 0
    envs: int = Field(4, ge=1)  # parallel environments (in-process: deterministic)
    eval_envs: int = Field(1, ge=1)  # environments the periodic evaluation batches its episodes over
    learning_rate: float = Field(3e-4, gt=0.0)
    n_steps: int = Field(2048, ge=8)  # per environment and rollout: long rollouts train better here
    n_epochs: int = Field(10, ge=1)
    ent_coef: float = Field(0.005, ge=0.0)
    batch_size: int = Field(128, ge=2)  # the paper's
    gamma: float = Field(0.9999, gt=0.0, le=1.0)  # the paper's
    net: list[int] = NET
    eval_every: int = Field(20_000, ge=1)  # timesteps between evaluations
    eval_episodes: int = Field(200, ge=1)  # seeded states, disjoint from the final evaluation
    final_episodes: int = Field(1000, ge=1)  # on the environment's default initial states
    # Training states: traffic starts closer to the ego than in the evaluation's default
    # states, the ego often on a lane centre and the first vehicle often in its lane, so
    # the rarer close encounters are practised often enough.
    env_config: dict = {"traffic_spread": [-12.0, 20.0], "ego_in_lane": 0.5, "same_lane": 0.5}
    normalize_reward: bool = False  # VecNormalize the returns during training
    lr_decay: bool = False  # learning rate falls linearly to 0 (the kickstart's: steadier fine-tuning)
    # Safety mask (module docstring): MaskablePPO over mdp.safe_actions; False: plain PPO.
    masked: bool = False
    # Kickstart (module docstring): states labelled by the greedy lookahead; 0: from scratch.
    pretrain_states: int = Field(0, ge=0)
    pretrain_epsilon: float = Field(0.3, ge=0.0, le=1.0)  # chance of a random action in the labelling rollout
    pretrain_epochs: int = Field(30, ge=1)

    @classmethod
    def recipe(cls, variant: str = "vehicle", **overrides) -> "TrainConfig":
        """The config of ``variant``'s shipped model (``RECIPES``), with ``overrides``."""
        return cls(**{"variant": variant, **RECIPES[variant], **overrides})

    def environment(self) -> dict:
        """The training environment's config: ``env_config`` in the chosen variant."""
        return {**self.env_config, "variant": self.variant}


@dataclass(frozen=True)
class TrainResult:
    model_path: Path
    card_path: Path
    card: dict


def train(config: TrainConfig, out: Path, progress_bar: bool = True, tensorboard: Path | None = None) -> TrainResult:
    torch.set_num_threads(1)  # tiny networks: threads only add overhead and nondeterminism
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    env_config = config.environment()
    vec = make_vec_env("ladfn-waypoint-v0", n_envs=config.envs, seed=config.seed, env_kwargs={"config": env_config})
    eval_env = make_vec_env("ladfn-waypoint-v0", n_envs=config.eval_envs, seed=10_000 + config.seed,
                            env_kwargs={"config": env_config})
    if config.normalize_reward:
        from stable_baselines3.common.vec_env import VecNormalize

        vec = VecNormalize(vec, norm_obs=False, norm_reward=True, gamma=config.gamma)
        eval_env = VecNormalize(eval_env, norm_obs=False, norm_reward=False, training=False)
    logs = tensorboard if tensorboard is not None and importlib.util.find_spec("tensorboard") else None
    algo = MaskablePPO if config.masked else PPO
    model = algo(
        "MlpPolicy", vec, n_steps=config.n_steps, batch_size=config.batch_size,
        learning_rate=(lambda left: left * config.learning_rate) if config.lr_decay else config.learning_rate,
        n_epochs=config.n_epochs, gamma=config.gamma, ent_coef=config.ent_coef, seed=config.seed, device="cpu",
        policy_kwargs={"net_arch": {"pi": list(config.net), "vf": list(config.net)}, "activation_fn": torch.nn.ReLU},
        tensorboard_log=str(logs) if logs else None, verbose=0,
    )
    start = time.perf_counter()
    cloned = pretrain(model, config) if config.pretrain_states else None
    pretrain_wall = time.perf_counter() - start
    best_dir = out.parent / f".{out.stem}_best"
    evaluator = MaskableEvalCallback if config.masked else EvalCallback
    callback = evaluator(eval_env, n_eval_episodes=config.eval_episodes,
                         eval_freq=max(1, config.eval_every // config.envs), best_model_save_path=str(best_dir),
                         deterministic=True, verbose=0)
    model.learn(total_timesteps=config.timesteps, callback=callback, progress_bar=progress_bar)
    wall = time.perf_counter() - start  # kickstart and PPO
    best = best_dir / "best_model.zip"
    if best.exists():
        model = algo.load(best, device="cpu")
    model.save(out)
    final = evaluate(ppo_policy(model), episodes=config.final_episodes, seed=0, config={"variant": config.variant})
    card = {
        "variant": config.variant,
        "config": {**config.model_dump(), "env_config": env_config},
        "seed": config.seed,
        "timesteps": config.timesteps,
        "wall_time_s": round(wall, 1),
        "steps_per_s": round(config.timesteps / (wall - pretrain_wall), 1),  # PPO's
        "pretrain": None if cloned is None else {**cloned, "wall_time_s": round(pretrain_wall, 1)},
        "best_eval_mean_reward": float(callback.best_mean_reward),
        "evaluation": final.as_dict(),
        "algorithm": algo.__name__,
        "torch": torch.__version__,
    }
    card_path = out.with_suffix(".json")
    card_path.write_text(json.dumps(card, indent=2) + "\n")
    for leftover in best_dir.glob("*"):
        leftover.unlink()
    if best_dir.exists():
        best_dir.rmdir()
    vec.close()
    eval_env.close()
    return TrainResult(out.with_suffix(".zip"), card_path, card)


def pretrain(model: PPO | MaskablePPO, config: TrainConfig) -> dict:
    """Kickstart (module docstring): clone the greedy lookahead into ``model``'s actor and
    fit its critic to returns-to-go, in place. Returns the figures the card keeps."""
    obs, labels, returns = _greedy_rollout(config)
    obs, labels, returns = torch.as_tensor(obs), torch.as_tensor(labels), torch.as_tensor(returns)
    policy = model.policy
    optimizer = torch.optim.Adam(policy.parameters(), lr=1e-3)  # its own: PPO's Adam starts fresh
    order = torch.Generator().manual_seed(config.seed)
    for _ in range(config.pretrain_epochs):
        for batch in torch.randperm(len(obs), generator=order).split(256):
            values, log_prob, _ = policy.evaluate_actions(obs[batch], labels[batch])
            loss = -log_prob.mean() + 0.5 * torch.mean((values.flatten() - returns[batch]) ** 2)
            optimizer.zero_grad()
            loss.backward()
            optimizer.step()
    with torch.no_grad():
        agree = float((policy.get_distribution(obs).distribution.probs.argmax(dim=1) == labels).float().mean())
    return {"states": len(obs), "agreement": round(agree, 4)}


def _greedy_rollout(config: TrainConfig) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Whole episodes of the training distribution, each step labelled with greedy's action
    and its return-to-go; the rollout takes a random action with ``pretrain_epsilon`` so
    the clone also sees the states a mistake leads to."""
    env = environment(config.environment())
    rng = np.random.default_rng(config.seed)
    observations, labels, returns = [], [], []
    obs, _ = env.reset(seed=20_000 + config.seed)
    episode, rewards = [], []
    while len(observations) < config.pretrain_states:
        label = greedy(env.unwrapped.state, obs, env)
        episode.append((obs, label))
        explore = rng.uniform() < config.pretrain_epsilon
        obs, reward, terminated, truncated, _ = env.step(int(rng.integers(len(mdp.ACTIONS))) if explore else label)
        rewards.append(reward)
        if terminated or truncated:
            observations += [o for o, _ in episode]
            labels += [a for _, a in episode]
            returns += list(np.cumsum(rewards[::-1])[::-1])
            episode, rewards = [], []
            obs, _ = env.reset()
    env.close()
    return (np.asarray(observations, dtype=np.float32), np.asarray(labels, dtype=np.int64),
            np.asarray(returns, dtype=np.float32))


def load_model(path: Path) -> PPO | MaskablePPO:
    """A trained model, PPO or MaskablePPO as its file says (the policy class it saved)."""
    path = Path(path)
    with zipfile.ZipFile(path) as archive:
        policy = json.loads(archive.read("data"))["policy_class"].get("__module__", "")
    return (MaskablePPO if policy.startswith("sb3_contrib") else PPO).load(path, device="cpu")


def environment(config: dict | None = None) -> gym.Env:
    return gym.make("ladfn-waypoint-v0", config=config or {})
