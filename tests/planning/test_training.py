"""The training tool's function on a tiny budget: the best model, its card, clean-up."""

from __future__ import annotations

import json

from ladfn_sumo.planning.training import TrainConfig, load_model, train


def test_train_writes_the_best_model_and_its_card(tmp_path):
    config = TrainConfig(timesteps=512, envs=2, n_steps=64, net=[8], eval_every=128, eval_episodes=5, final_episodes=10)
    result = train(config, tmp_path / "tiny", progress_bar=False)
    card = json.loads(result.card_path.read_text())
    assert card == result.card and card["timesteps"] == 512 and card["seed"] == 0
    assert card["evaluation"]["episodes"] == 10 and 0.0 <= card["evaluation"]["success_rate"] <= 1.0
    assert load_model(result.model_path).observation_space.shape == (14,)
    assert not (tmp_path / ".tiny_best").exists()  # the checkpoint folder is cleaned up
