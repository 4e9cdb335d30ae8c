"""The paper's waypoint MDP as a highway-env environment, ``ladfn-waypoint-v0``.

highway-env's ``AbstractEnv`` owns the order of ``step()``; this subclass fills its
hooks with the abstraction of ``mdp.py`` (one transition per step, only the vehicles the
state needs), so PPO trains on it at thousands of steps per second. A highway-env road
and vehicles mirror the state for the viewer (``render_mode="rgb_array"``).

Variant (``variant``, ``mdp.Dynamics``): ``vehicle`` (default) or ``paper``; the
observation, the dynamics and the collision test follow it (``mdp``, ``observation``).

Observation (``slots`` traffic slots, default 2 as in the paper), normalised for the
network and clipped to [-1, 1]:

    x_e / 50 m, y_e / 10 m, y_c, edge_l / 10 m, edge_r / 10 m, k / duration, [v_e / 5 m/step,]
    per slot (nearest vehicles first): presence, (x_i - x_e) / 25 m, (y_i - y_e) / 10 m, v_i / 5 m/step,
        [length_i / 10 m]

Traffic positions are given relative to the ego (the same information as the paper's RL
frame coordinates, x_e being in the state, but at the resolution that collisions need).

Horizon: an episode is the paper's 10 planner steps and its end is the MDP's terminal
(``terminated``), not a time-limit truncation; k, the steps already taken, is in the
observation so the value of a state is that of the steps it has left. (Treated as a
truncation, stable-baselines3 bootstraps the value past step 10: the critic then chases
an ever-growing infinite-horizon return, 20-35 for 10-step returns near 10, and the
policy learns from noisy advantages.)

Configuration (highway-env's config dict; ``reward`` is checked by ``RewardConfig``):
``duration`` 10 steps, ``step_duration`` 0.4 s, ``cruise_speed`` 8 m/s, ``max_traffic``
2 vehicles, ``lanes`` [2, 5], ``lane_width`` 3.5 m, ``traffic_speed`` [4, 11] m/s,
``ego_speed`` [0, 11] m/s with ``ego_at_rest`` 0.25 of episodes starting from standstill
(vehicle variant; the loop's ego starts at rest), ``vans`` 0.5 of vehicles vans (else
cars, the loop's sizes).
"""

from __future__ import annotations

import numpy as np
from gymnasium import spaces
from highway_env.envs.common.abstract import AbstractEnv
from highway_env.envs.common.action import ActionType
from highway_env.envs.common.observation import ObservationType
from highway_env.road.lane import StraightLane
from highway_env.road.road import Road, RoadNetwork
from highway_env.vehicle.kinematics import Vehicle

from ladfn_sumo.geometry import boxes_overlap
from ladfn_sumo.planning import mdp
from ladfn_sumo.planning.mdp import Dynamics, PlannerState
from ladfn_sumo.planning.observation import EPISODE_STEPS, encode, observation_size
from ladfn_sumo.simulation.vehicles import SIZES


class StateObservation(ObservationType):
    def __init__(self, env: "WaypointEnv", slots: int = 2, **kwargs) -> None:
        super().__init__(env)
        self.slots = slots

    def space(self) -> spaces.Space:
        return spaces.Box(-1.0, 1.0, shape=(observation_size(self.slots, self.env.config["variant"]),),
                          dtype=np.float32)

    def observe(self) -> np.ndarray:
        return encode(self.env.state, self.slots, self.env.steps, self.env.config["duration"],
                      self.env.config["variant"])


class WaypointAction(ActionType):
    """20 waypoints: a_x in {1, 2, 3, 5} m x a_y in {-2, -1, 0, 1, 2} m (index = 5 i_x + i_y)."""

    def space(self) -> spaces.Space:
        return spaces.Discrete(len(mdp.ACTIONS))

    @property
    def vehicle_class(self):
        return Vehicle

    def act(self, action) -> None:  # the environment applies the MDP's transition itself
        pass

    def get_available_actions(self) -> list[int]:
        return list(range(len(mdp.ACTIONS)))


class WaypointEnv(AbstractEnv):
    @classmethod
    def default_config(cls) -> dict:
        config = super().default_config()
        config.update({
            "observation": {"type": "LadfnState", "slots": 2},
            "action": {"type": "LadfnWaypoint"},
            "simulation_frequency": 1,  # one transition per planner step
            "policy_frequency": 1,
            "variant": "vehicle",  # the MDP (mdp.Dynamics): vehicle or paper
            "dynamics": {},  # overrides of mdp.Dynamics (tick, speed, max_lateral_slope, ego size)
            "duration": EPISODE_STEPS,  # [steps]
            "step_duration": 0.4,  # [s] one planner step
            "cruise_speed": 8.0,  # [m/s] the speed the progress term rewards most
            "max_traffic": 2,  # vehicles, 0..max_traffic per episode
            "lanes": [2, 5],  # lanes per road, drawn uniformly
            "lane_width": 3.5,  # [m]
            "traffic_speed": [4.0, 11.0],  # [m/s]
            "ego_speed": [0.0, 11.0],  # [m/s] the ego's at the start (vehicle variant)
            "ego_at_rest": 0.25,  # chance the ego starts from standstill (vehicle variant)
            "vans": 0.5,  # chance a vehicle is a van (else a car)
            "traffic_spread": [-20.0, 30.0],  # [m] where traffic starts, relative to the ego
            "ego_in_lane": 0.0,  # chance the ego starts on a lane centre (else anywhere across)
            "same_lane": 0.0,  # chance the first vehicle starts in the ego's lane
            "reward": {},  # overrides of RewardConfig
            "screen_width": 900,
            "screen_height": 250,
            "scaling": 7.0,
            "centering_position": [0.3, 0.5],
        })
        return config

    def define_spaces(self) -> None:
        self.observation_type = StateObservation(self, **self.config["observation"])
        self.action_type = WaypointAction(self, **self.config["action"])
        self.observation_space = self.observation_type.space()
        self.action_space = self.action_type.space()

    @property
    def cruise(self) -> float:
        """The reference speed a_ref [m/step]."""
        return self.config["cruise_speed"] * self.config["step_duration"]

    def _reset(self) -> None:
        self.reward_config = mdp.reward_config(self.config["variant"], self.config["reward"])
        self.dynamics = Dynamics(variant=self.config["variant"], step_duration=self.config["step_duration"],
                                 **self.config["dynamics"])
        options = getattr(self, "_initial_state", None)
        self.state = options if options is not None else self._random_state()
        self._initial_state = None
        self.outcome: mdp.Outcome | None = None
        self._every_motion: tuple = (None, None)
        self._build_road()

    def reset_to(self, state: PlannerState):
        """Start an episode from a given state (tests, evaluation)."""
        self._initial_state = state
        return self.reset()

    def _random_state(self) -> PlannerState:
        rng = self.np_random
        lanes = int(rng.integers(self.config["lanes"][0], self.config["lanes"][1] + 1))
        half = 0.5 * lanes * self.config["lane_width"]
        margin = mdp.reward_config(self.config["variant"], self.config["reward"]).edge_margin
        y_e = float(rng.uniform(-half + margin, half - margin))
        if rng.uniform() < self.config["ego_in_lane"]:
            y_e = -half + (int(rng.integers(lanes)) + 0.5) * self.config["lane_width"] + float(rng.uniform(-0.3, 0.3))
        roll = rng.uniform()
        if roll < 0.3:
            y_c = float(rng.choice([-1, 1]) * rng.uniform(0.7, 1.0))
        elif roll < 0.6:
            y_c = float(rng.uniform(-0.3, 0.3))
        else:
            y_c = float(rng.uniform(-1.0, 1.0))
        v_e = 0.0
        if self.config["variant"] == "vehicle" and rng.uniform() >= self.config["ego_at_rest"]:
            v_e = float(rng.uniform(*self.config["ego_speed"])) * self.config["step_duration"]
        return PlannerState(0.0, y_e, y_c, half, -half, self._random_traffic(lanes, half, y_e), v_e)

    def _random_traffic(self, lanes: int, half: float, y_e: float) -> np.ndarray:
        rng = self.np_random
        count = int(rng.integers(0, self.config["max_traffic"] + 1))
        low, high = (v * self.config["step_duration"] for v in self.config["traffic_speed"])
        cars = []
        own = int(np.clip((y_e + half) // self.config["lane_width"], 0, lanes - 1))
        while len(cars) < count:
            lane = own if not cars and rng.uniform() < self.config["same_lane"] else int(rng.integers(lanes))
            car = (float(rng.uniform(*self.config["traffic_spread"])), -half + (lane + 0.5) * self.config["lane_width"],
                   float(rng.uniform(low, high)))
            if self.config["variant"] == "paper":  # the paper's states, drawn as they always were: sizes unused
                if np.hypot(car[0], car[1] - y_e) > 5.0:
                    cars.append((*car, *mdp.CAR))
                continue
            size = SIZES["van" if rng.uniform() < self.config["vans"] else "car"][1:3]
            ego = (0.0, y_e, 0.0, self.dynamics.ego_length, self.dynamics.ego_width)
            if np.hypot(car[0], car[1] - y_e) > 5.0 and not boxes_overlap(ego, (car[0], car[1], 0.0, *size), 1.0):
                cars.append((*car, *size))
        return np.array(cars, dtype=float).reshape(-1, 5)

    def _simulate(self, action=None) -> None:
        action = int(action)
        known, moved = self._every_motion  # the mask's motions of this state, when it was asked
        taken = moved.take(action) if known is self.state else None
        self.outcome = mdp.outcomes(self.state, [action], self.reward_config, self.cruise, self.dynamics, taken)[0]
        self.state = self.outcome.state
        self.steps += 1
        if self.render_mode is not None:
            self._sync_vehicles()

    def action_masks(self) -> np.ndarray:
        """The safe actions of the current state (``mdp.safe_actions``), for masked PPO; the
        step that follows reuses the motion of the action taken."""
        self._every_motion = (self.state, mdp.motions(self.state, mdp.EVERY_ACTION, self.dynamics))
        return mdp.safe_actions(self.state, self.reward_config, self.dynamics, self._every_motion[1])

    def _reward(self, action) -> float:
        return self.outcome.reward

    def _rewards(self, action) -> dict[str, float]:
        if self.outcome is None:
            return {name: 0.0 for name in mdp.TERMS}
        return dict(self.outcome.rewards)

    def _is_terminated(self) -> bool:  # the horizon is the MDP's terminal (module docstring)
        done = self.outcome is not None and (self.outcome.collided or self.outcome.departed)
        return done or self.steps >= self.config["duration"]

    def _is_truncated(self) -> bool:
        return False

    def _info(self, obs, action=None) -> dict:
        done = self.outcome
        return {
            "rewards": self._rewards(action),
            "collision": bool(done and done.collided),
            "departure": bool(done and done.departed),
            "action": action,
        }

    # -- the highway-env mirror, for the viewer (y is flipped: highway-env draws right positive)
    def _build_road(self) -> None:
        network = RoadNetwork()
        width = self.config["lane_width"]
        lanes = int(round((self.state.edge_l - self.state.edge_r) / width))
        for k in range(lanes):
            y = -(self.state.edge_r + (k + 0.5) * width)
            network.add_lane("a", "b", StraightLane([-60.0, y], [400.0, y], width=width))
        self.road = Road(network=network, np_random=self.np_random)
        self.vehicle = Vehicle(self.road, [self.state.x_e, -self.state.y_e], 0.0,
                               self.cruise / self.config["step_duration"])
        self.road.vehicles = [self.vehicle] + [Vehicle(self.road, [x, -y], 0.0, v / self.config["step_duration"])
                                               for x, y, v, *_ in self.state.traffic]

    def _sync_vehicles(self) -> None:
        ego, *others = self.road.vehicles
        ego.position = np.array([self.state.x_e, -self.state.y_e])
        ego.crashed = bool(self.outcome and self.outcome.collided)
        for vehicle, (x, y, *_) in zip(others, self.state.traffic):
            vehicle.position = np.array([x, -y])
