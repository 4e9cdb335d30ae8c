"""The training tool's function on a tiny budget: the best model, its card, clean-up, and
the model it writes driving the runtime planner (masked and plain PPO); the kickstart
clones the greedy lookahead."""

from __future__ import annotations

import json

import numpy as np
import pytest
import torch
from sb3_contrib import MaskablePPO
from stable_baselines3 import PPO

from ladfn_sumo.errors import ConfigError
from ladfn_sumo.planning import mdp
from ladfn_sumo.planning.evaluate import greedy
from ladfn_sumo.planning.mdp import PlannerState, RewardConfig
from ladfn_sumo.planning.planner import Planner, PlannerConfig
from ladfn_sumo.planning.training import NET, TrainConfig, environment, load_model, pretrain, train


@pytest.mark.parametrize("masked, algorithm", [(True, MaskablePPO), (False, PPO)])
def test_train_writes_the_best_model_and_its_card(tmp_path, masked, algorithm):
    config = TrainConfig(timesteps=512, envs=2, n_steps=64, net=[8], eval_every=128, eval_episodes=5, final_episodes=10,
                         masked=masked, pretrain_states=200, pretrain_epochs=2)
    result = train(config, tmp_path / "tiny", progress_bar=False)
    card = json.loads(result.card_path.read_text())
    assert card == result.card and card["timesteps"] == 512 and card["seed"] == 0
    assert card["algorithm"] == algorithm.__name__
    assert card["evaluation"]["episodes"] == 10 and 0.0 <= card["evaluation"]["success_rate"] <= 1.0
    assert card["pretrain"]["states"] >= 200 and 0.0 <= card["pretrain"]["agreement"] <= 1.0
    model = load_model(result.model_path)
    assert type(model) is algorithm and model.observation_space.shape == (17,)
    assert card["variant"] == "vehicle" and card["config"]["env_config"]["variant"] == "vehicle"
    assert not (tmp_path / ".tiny_best").exists()  # the checkpoint folder is cleaned up

    planner = Planner(PlannerConfig(model=result.model_path))
    assert planner.masked == masked
    # a van at rest 9 m ahead (centre to centre) of an ego at 8 m/s in its lane: the fast actions hit it
    wall = PlannerState(0.0, 0.0, 0.0, 5.25, -5.25, np.array([[9.0, 0.0, 0.0, 5.8, 2.1]]), 3.2)
    if masked:  # an untrained policy still never picks an action the mask forbids
        safe = mdp.safe_actions(wall, RewardConfig(), planner.dynamics)
        assert not safe.all() and safe[planner.action(wall)]
    plan = planner.plan(wall, 3)
    assert plan.waypoints.shape == (4, 2) and plan.speeds.shape == (3,)
    with pytest.raises(ConfigError, match="tiny.json: the model was trained on the vehicle MDP, not the paper one"):
        Planner(PlannerConfig(model=result.model_path, variant="paper"))


def _agreement(model, episodes: int, variant: str) -> float:
    """How often the model's deterministic action is greedy's, along greedy's own episodes
    from the evaluation's default states (not the training distribution's)."""
    env = environment({"variant": variant})
    same = total = 0
    for seed in range(episodes):
        obs, _ = env.reset(seed=seed)
        done = False
        while not done:
            label = greedy(env.unwrapped.state, obs, env)
            same += int(model.predict(obs, deterministic=True)[0]) == label
            total += 1
            obs, _, terminated, truncated, _ = env.step(label)
            done = terminated or truncated
    return same / total


def test_the_kickstart_clones_the_greedy_lookahead_deterministically():
    """On the paper's MDP, where 3 000 states suffice (the vehicle MDP's greedy depends on the
    ego's speed too: the shipped model's clone of 100 000 states agrees on 88.9 %, its card)."""
    config = TrainConfig(variant="paper", pretrain_states=3000, net=NET)
    models = [PPO("MlpPolicy", environment(config.environment()), seed=0, device="cpu",
                  policy_kwargs={"net_arch": list(NET)}) for _ in range(2)]
    before = _agreement(models[0], 100, "paper")
    cloned = [pretrain(model, config) for model in models][0]
    after = _agreement(models[0], 100, "paper")
    # measured: 0.24 untrained (it mostly picks greedy's most common action), 0.91 cloned
    assert before < 0.5 and after > 0.8 and cloned["agreement"] > 0.6
    for a, b in zip(models[0].policy.parameters(), models[1].policy.parameters()):
        assert torch.equal(a, b)  # same seed, same clone
