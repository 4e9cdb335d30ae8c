"""Behaviour of the shipped PPO planner on hand-built states."""

from __future__ import annotations

import numpy as np
import pytest

from ladfn_sumo.planning.mdp import PlannerState
from ladfn_sumo.planning.planner import Planner, PlannerConfig

EDGE = 5.25  # three 3.5 m lanes


@pytest.fixture(scope="module")
def planner():
    return Planner(PlannerConfig())


def _state(y_e=0.0, y_c=0.0, traffic=()):
    return PlannerState(0.0, y_e, y_c, EDGE, -EDGE, np.array(traffic, dtype=float).reshape(-1, 3))


@pytest.mark.parametrize("side", [1.0, -1.0])
def test_features_on_one_side_pull_it_there_and_it_stays_on_the_road(planner, side):
    path = planner.plan(_state(y_c=side * 0.95))
    assert side * path[-1, 1] > 2.0
    assert np.all(np.abs(path[:, 1]) <= EDGE - 1.0 + 1e-9)
    assert np.all(np.diff(path[:, 0]) > 0)


def test_features_on_both_sides_keep_it_nearly_straight(planner):
    path = planner.plan(_state(y_e=0.5, y_c=0.0))
    assert np.abs(path[:, 1] - 0.5).max() <= 1.0 + 1e-9


def test_a_slow_vehicle_just_ahead_makes_it_open_the_gap_without_collision(planner):
    slow = (8.0, 0.0, 1.0)  # 8 m ahead in the ego's lane at 2.5 m/s
    state = _state(traffic=[slow])
    path = planner.plan(state)
    car = np.array([slow[0] + slow[2] * k for k in range(len(path))])
    gap = np.hypot(car - path[:, 0], slow[1] - path[:, 1])
    assert gap.min() >= 3.0
    lateral = np.abs(path[:, 1] - slow[1])
    assert gap[-1] > gap[0] or lateral[-1] >= 3.0


def test_a_model_with_another_observation_is_refused_with_its_path():
    from ladfn_sumo.errors import ConfigError

    with pytest.raises(ConfigError, match="ladfn_ppo.zip: the model observes 14 values, this planner gives 18"):
        Planner(PlannerConfig(slots=3))


def test_a_file_that_is_no_model_is_refused_with_its_path(tmp_path):
    from ladfn_sumo.errors import ConfigError

    bad = tmp_path / "model.zip"
    bad.write_text("not a zip")
    with pytest.raises(ConfigError, match="model.zip: not a stable-baselines3 model file"):
        Planner(PlannerConfig(model=bad))

