"""The waypoint MDP as a highway-env environment: API checks, spaces, reward formulas."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env as gym_check_env
from stable_baselines3.common.env_checker import check_env as sb3_check_env

import ladfn_sumo.planning
from ladfn_sumo.planning import mdp
from ladfn_sumo.planning.mdp import Dynamics, PlannerState, RewardConfig

PAPER, VEHICLE = Dynamics(variant="paper"), Dynamics()


def test_registered_and_registering_twice_is_harmless():
    ladfn_sumo.planning.register_envs()
    env = gym.make("ladfn-waypoint-v0")
    assert env.action_space.n == 20
    assert env.observation_space.shape == (17,)  # the vehicle MDP: + the ego's speed, + a length a slot
    assert gym.make("ladfn-waypoint-v0", config={"variant": "paper"}).observation_space.shape == (14,)


@pytest.mark.parametrize("variant", ["vehicle", "paper"])
def test_gymnasium_and_sb3_check_env(variant):
    gym_check_env(gym.make("ladfn-waypoint-v0", config={"variant": variant}).unwrapped, skip_render_check=True)
    sb3_check_env(gym.make("ladfn-waypoint-v0", config={"variant": variant}).unwrapped)


def test_rollouts_stay_inside_the_observation_space_and_end_within_10_steps():
    env = gym.make("ladfn-waypoint-v0", config={"max_traffic": 2})
    rng = np.random.default_rng(0)
    for seed in range(40):
        obs, _ = env.reset(seed=seed)
        for step in range(1, 11):
            assert env.observation_space.contains(obs)
            obs, _, terminated, truncated, info = env.step(int(rng.integers(20)))
            assert set(info["rewards"]) == {"feature", "traffic", "progress", "lateral", "collision", "departure"}
            if terminated or truncated:
                break
        assert step <= 10 and (terminated or truncated)


def test_the_tenth_step_is_terminal_and_the_steps_taken_are_observed():
    """The horizon ends the MDP (no value bootstrapped past it): terminated, not truncated."""
    env = gym.make("ladfn-waypoint-v0", config={"max_traffic": 0})
    env.reset(seed=0)
    env.unwrapped.reset_to(_state(y_e=0.0))
    cruise = mdp.ACTIONS.index((3.0, 0.0))
    for k in range(1, 11):
        obs, _, terminated, truncated, _ = env.step(cruise)
        assert obs[5] == pytest.approx(k / 10)
        assert terminated == (k == 10) and not truncated


def test_traffic_slots_are_configurable():
    env = gym.make("ladfn-waypoint-v0", config={"observation": {"type": "LadfnState", "slots": 4}})
    assert env.observation_space.shape == (7 + 20,)


def test_render_rgb_array():
    env = gym.make("ladfn-waypoint-v0", render_mode="rgb_array")
    env.reset(seed=1)
    env.step(12)
    frame = env.render()
    assert frame.ndim == 3 and frame.shape[2] == 3


def _state(y_e=0.0, y_c=0.0, traffic=(), v_e=0.0):
    traffic = np.array(traffic, dtype=float)
    return PlannerState(0.0, y_e, y_c, 5.25, -5.25, traffic.reshape(len(traffic), -1) if len(traffic) else traffic, v_e)


def test_feature_reward_is_the_papers_formula():
    config = RewardConfig()
    action = mdp.ACTIONS.index((3.0, 1.0))
    out = mdp.step(_state(y_e=1.0, y_c=0.8), action, config, 3.2, PAPER)
    y_min, y_max = -5.25 + config.edge_margin, 5.25 - config.edge_margin
    y_hat = 2 * (2.0 - y_min) / (y_max - y_min) - 1
    expected = config.K1 * 0.8**3 * y_hat - config.K2 * (1 - 0.8**3) * 1.0
    assert out.rewards["feature"] == pytest.approx(expected)
    assert out.rewards["traffic"] == 0.0
    assert out.rewards["progress"] == pytest.approx(config.progress * 3.0 / 3.2)


def test_traffic_reward_is_the_papers_formula_and_replaces_f_in_proximity():
    config = RewardConfig()
    action = mdp.ACTIONS.index((5.0, -2.0))
    near, far = (6.0, 3.5, 3.0), (40.0, -3.5, 3.0)  # (x, y, v [m/step])
    out = mdp.step(_state(y_e=0.0, y_c=1.0, traffic=[near, far]), action, config, 3.2, PAPER)
    gap_after, gap_before = abs(3.5 - (-2.0)), abs(3.5 - 0.0)
    expected = config.K3 * abs(5.0 - 3.0) + config.K4 * (gap_after - gap_before)
    assert out.rewards["traffic"] == pytest.approx(expected)  # only the near vehicle counts
    assert out.rewards["feature"] == 0.0  # R = P T + (1 - P) F with P = 1
    assert out.rewards["progress"] == pytest.approx(config.progress * (3.2 - 1.8) / 3.2)
    assert out.rewards["lateral"] == pytest.approx(-config.K5 * 2.0)  # near traffic, lateral motion costs
    assert mdp.reward_config("paper").K5 == 0.0  # ... but not in the paper's own MDP


def test_collision_and_departure_end_with_penalties():
    config = RewardConfig()
    crash = mdp.step(_state(traffic=[(3.0, 0.0, 0.0)]), mdp.ACTIONS.index((3.0, 0.0)), config, 3.2, PAPER)
    assert crash.collided and crash.rewards["collision"] == -config.collision_penalty
    off = mdp.step(_state(y_e=4.0), mdp.ACTIONS.index((1.0, 2.0)), config, 3.2, PAPER)
    assert off.departed and off.rewards["departure"] == -config.departure_penalty


def test_safe_actions_are_those_whose_step_neither_collides_nor_departs():
    """The safety mask is the MDP's own one-step tests, for every action at once."""
    env = gym.make("ladfn-waypoint-v0", config={"traffic_spread": [-12.0, 20.0], "same_lane": 0.5})
    inner, rng, masked = env.unwrapped, np.random.default_rng(0), 0
    for seed in range(100):
        env.reset(seed=seed)
        for _ in range(10):
            outcomes = [mdp.step(inner.state, a, inner.reward_config, inner.cruise, inner.dynamics) for a in range(20)]
            expected = np.array([not (o.collided or o.departed) for o in outcomes])
            assert np.array_equal(inner.action_masks(), expected if expected.any() else np.ones(20, dtype=bool))
            masked += int((~expected).any())
            _, _, terminated, _, _ = env.step(int(rng.choice(np.flatnonzero(inner.action_masks()))))
            if terminated:
                break
    assert masked > 50  # the cases exercised include masked actions


def test_with_no_safe_action_every_action_stays_allowed():
    boxed_in = _state(traffic=[(x + 1.0, y, 0.0) for x in (1.0, 2.0, 3.0, 5.0) for y in (-2.0, -1.0, 0.0, 1.0, 2.0)])
    assert mdp.safe_actions(boxed_in, RewardConfig(), PAPER).all()


def test_even_power_is_refused():
    with pytest.raises(ValueError, match="odd"):
        RewardConfig(O=2)


def test_tiny_ppo_learn_runs():
    from stable_baselines3 import PPO

    env = gym.make("ladfn-waypoint-v0")
    model = PPO("MlpPolicy", env, n_steps=64, batch_size=32, n_epochs=1, policy_kwargs={"net_arch": [8]}, seed=0,
                device="cpu")
    model.learn(total_timesteps=256)
    action, _ = model.predict(env.reset(seed=0)[0], deterministic=True)
    assert env.action_space.contains(int(action))


# -- the vehicle MDP: the loop's car, checked against closed forms and shapely


def test_from_rest_the_ego_accelerates_as_the_loops_speed_controller_allows():
    """+2.5 m/s^2 at most (SpeedConfig): after 0.4 s from rest 1 m/s and 0.2 m, whatever
    speed the waypoint asks; at speed it follows with the controller's 1 s lag."""
    out = mdp.transition(_state(), mdp.ACTIONS.index((5.0, 0.0)), VEHICLE)
    assert out.v_e / 0.4 == pytest.approx(1.0) and out.x_e == pytest.approx(0.5 * 2.5 * 0.4**2)
    cruising = mdp.transition(_state(v_e=3.2), mdp.ACTIONS.index((3.0, 0.0)), VEHICLE)  # 8 -> 7.5 m/s asked
    expected = 8.0 - 0.5 * (1 - (1 - 0.1) ** 4)  # four ticks of a = (target - v) / 1 s
    assert cruising.v_e / 0.4 == pytest.approx(expected)
    assert mdp.transition(_state(), mdp.ACTIONS.index((5.0, 0.0)), PAPER).x_e == 5.0  # the paper's jumps there


def test_it_moves_sideways_at_most_the_lateral_slope_of_what_it_drives():
    out = mdp.transition(_state(v_e=3.2), mdp.ACTIONS.index((3.0, 2.0)), VEHICLE)
    assert 0.0 < out.y_e <= 0.2 * out.x_e + 1e-9
    assert out.y_e == pytest.approx(0.2 * out.x_e, rel=1e-9)  # the whole step at the limit


def test_collisions_are_the_boxes_with_the_margin_not_the_papers_circle():
    from shapely.geometry import box

    van = (5.5, 0.0, 0.0, 5.8, 2.1)  # 5.5 m ahead, at rest: its back 0.3 m from the ego's front
    stay = mdp.ACTIONS.index((1.0, 0.0))
    vehicle_hit = mdp.step(_state(traffic=[van]), stay, RewardConfig(), 3.2, VEHICLE)
    paper_hit = mdp.step(_state(traffic=[van]), stay, RewardConfig(), 3.2, PAPER)
    gap = box(0, -0.95, 2.3 + vehicle_hit.state.x_e, 0.95).distance(box(5.5 - 2.9, -1.05, 5.5 + 2.9, 1.05))
    assert gap < RewardConfig().collision_margin and vehicle_hit.collided  # within the margin: a hit
    assert not paper_hit.collided  # centres 4.5 m apart: outside the 3 m circle
    beside = mdp.step(_state(traffic=[(0.0, 3.5, 0.0, 4.5, 1.8)]), stay, RewardConfig(), 3.2, VEHICLE)
    assert not beside.collided  # a car in the next lane, 1.65 m clear
    assert mdp.step(_state(traffic=[(0.0, 2.0, 0.0)]), stay, RewardConfig(), 3.2, VEHICLE).collided


def test_a_faster_vehicle_behind_brakes_for_the_ego_as_sumo_does():
    chaser = (-12.0, 0.0, 4.0, 4.5, 1.8)  # 12 m behind in the ego's lane at 10 m/s, the ego from rest
    for dynamics, collides in ((VEHICLE, False), (PAPER, True)):
        state, hit = _state(traffic=[chaser]), False
        for _ in range(10):
            out = mdp.step(state, mdp.ACTIONS.index((1.0, 0.0)), RewardConfig(), 3.2, dynamics)
            state, hit = out.state, hit or out.collided
        assert hit == collides
