"""Behaviour of the shipped PPO planners on hand-built states: the vehicle MDP's (the
default) and the paper MDP's; gaps checked with shapely boxes, not the MDP's own test."""

from __future__ import annotations

import numpy as np
import pytest
from shapely.geometry import box

from ladfn_sumo.planning.mdp import PlannerState
from ladfn_sumo.planning.planner import Planner, PlannerConfig

EDGE = 5.25  # three 3.5 m lanes
CRUISE = 3.2  # [m/step] 8 m/s


@pytest.fixture(scope="module", params=["vehicle", "paper"])
def planner(request):
    return Planner(PlannerConfig(variant=request.param))


def _state(y_e=0.0, y_c=0.0, traffic=(), v_e=CRUISE):
    traffic = np.array(traffic, dtype=float)
    return PlannerState(0.0, y_e, y_c, EDGE, -EDGE, traffic.reshape(len(traffic), -1) if len(traffic) else traffic, v_e)


@pytest.mark.parametrize("side", [1.0, -1.0])
def test_features_on_one_side_pull_it_there_and_it_stays_on_the_road(planner, side):
    path = planner.plan(_state(y_c=side * 0.95)).waypoints
    assert side * path[-1, 1] > 2.0
    assert np.all(np.abs(path[:, 1]) <= EDGE - 1.0 + 1e-9)
    assert np.all(np.diff(path[:, 0]) > 0)


def test_features_on_both_sides_keep_it_nearly_straight(planner):
    path = planner.plan(_state(y_e=0.5, y_c=0.0)).waypoints
    assert np.abs(path[:, 1] - 0.5).max() <= 1.0 + 1e-9


def test_a_slow_vehicle_just_ahead_makes_it_open_the_gap_without_collision(planner):
    # a car in the ego's lane at 2.5 m/s: 8 m ahead of an ego at 8 m/s for the paper's MDP, whose ego
    # brakes at will; for the vehicle MDP that is a crash no car avoids (3.45 m bumper to bumper,
    # closing at 5.5 m/s, at most -5 m/s^2 with a 1 s lag, 0.2 m sideways a metre), so there the car
    # is 12 m ahead of an ego at 6 m/s
    vehicle = planner.config.variant == "vehicle"
    slow = (12.0 if vehicle else 8.0, 0.0, 1.0, 4.5, 1.8)
    plan = planner.plan(_state(traffic=[slow], v_e=2.4 if vehicle else CRUISE))
    path = plan.waypoints
    car = slow[0] + slow[2] * np.arange(len(path))
    if vehicle:  # the true boxes never touch
        gaps = [box(x - 2.3, y - 0.95, x + 2.3, y + 0.95).distance(box(c - 2.25, -0.9, c + 2.25, 0.9))
                for (x, y), c in zip(path, car)]
        assert min(gaps) > 0.0
    else:  # the paper's MDP promises its own rule only: centres 3 m apart (the boxes do touch)
        gaps = np.hypot(car - path[:, 0], slow[1] - path[:, 1])
        assert gaps.min() >= 3.0
    assert gaps[-1] > gaps[0] or abs(path[-1, 1]) >= 3.0  # it drops back or passes beside
    assert plan.speeds.shape == (10,) and np.all(plan.speeds > 0)


def test_a_model_with_another_observation_is_refused_with_its_path():
    from ladfn_sumo.errors import ConfigError

    with pytest.raises(ConfigError, match="ladfn_ppo.zip: the model observes 17 values, this planner gives 22"):
        Planner(PlannerConfig(slots=3))


def test_a_model_of_the_other_variant_is_refused_in_one_line(tmp_path):
    import shutil

    from ladfn_sumo.errors import ConfigError
    from ladfn_sumo.planning.planner import PAPER_MODEL

    for suffix in (".zip", ".json"):
        shutil.copy(PAPER_MODEL.with_suffix(suffix), (tmp_path / "old").with_suffix(suffix))
    with pytest.raises(ConfigError, match="old.json: the model was trained on the paper MDP, not the vehicle one; "
                                          "set planner.variant: paper"):
        Planner(PlannerConfig(model=tmp_path / "old.zip"))


def test_the_baselines_plan_without_a_model():
    keep = Planner(PlannerConfig(policy="keep-lane", model="/nonexistent.zip")).plan(_state(y_c=0.9)).waypoints
    assert np.allclose(keep[:, 1], 0.0)  # keep-lane never leaves its lane
    greedy = Planner(PlannerConfig(policy="greedy")).plan(_state(y_c=0.9)).waypoints
    assert greedy[-1, 1] > 1.0  # greedy goes for the features


def test_a_file_that_is_no_model_is_refused_with_its_path(tmp_path):
    from ladfn_sumo.errors import ConfigError

    bad = tmp_path / "model.zip"
    bad.write_text("not a zip")
    with pytest.raises(ConfigError, match="model.zip: not a stable-baselines3 model file"):
        Planner(PlannerConfig(model=bad))
