"""The LADFN waypoint MDP of the paper (§V), as pure functions on a small state, in two
variants on one code path (``Dynamics.variant``):

- ``paper``: the paper's MDP. The ego jumps to its waypoint each step (a_x is its speed
  in metres per step, from any speed, standstill included), a collision is a centre
  closer than ``collision_distance`` (3 m) to a vehicle's, the state has no ego speed.
- ``vehicle`` (the default): as faithful to the car as the closed loop is. The ego's
  speed v_e is in the state; over the step it drives towards its waypoint with the
  loop's own speed controller and limits (``control.vehicle.speed_command`` and
  ``bicycle_step``, tick by tick: a 1 s lag, +2.5 / -5 m/s^2), at most
  ``max_lateral_slope`` metres sideways per metre forward (what the loop's
  ``trackable_waypoints`` lets Stanley follow); traffic has the loop's car and van boxes,
  and a collision is the loop's own test (``geometry.boxes_overlap``) of the ego's box,
  heading along its motion and grown by ``collision_margin`` on every side (0.5 m: what
  the estimate may be off by, and a pass at less than half a metre counts as a hit),
  against the traffic's, at every tick of the step. A vehicle behind the ego in its lane brakes for it as SUMO's Krauss
  model does (its safe speed, tau 1 s, b 4.5 m/s^2, minGap 2.5 m: SUMO's defaults), so
  it does not run into the ego's back; every other vehicle keeps its speed.

Everything is in the RL frame: X along the road from the planning origin, Y lateral,
left positive, in metres. One planner step lasts ``step_duration`` seconds (0.4 s):
an action is the next waypoint (a_x, a_y) in the ego's frame, so a_x is the commanded
speed in metres per step (a_x = 3 m is 7.5 m/s), and traffic speeds enter the reward in
the same unit. Traffic keeps its lane and (but for the follower above) its speed during
an episode, and ``y_c`` is constant (as in the paper).

Reward, R = P T + (1 - P) F + G (paper eq. 2-4), with P the OR of the per-vehicle
proximity flags p_i (within ``proximity`` metres of the ego *before* the action), and
dx, dy the ego's motion over the step (= a_x, a_y in ``paper``):

- F = K1 y_c^O yhat_e - K2 (1 - |y_c^O|) |dy|, with yhat_e the ego's lateral position
  after the action scaled to [-1, 1] between the drivable limits. Both y_c and y_e are
  left positive here (the paper draws right positive); F only needs them to agree.
- T = sum_i p_i [K3 |dx - v_i| + K4 (|y_i' - y_e'| - |y_i - y_e|)]: reward for a speed
  unlike the nearby traffic's and for opening the lateral gap.
- G = progress - lateral - penalties: ``progress`` x (dx / a_ref, less the excess over
  a_ref, so a_ref = the cruise speed in m/step earns most); ``lateral`` = K5 |dy| when
  P = 1 (and always with ``lateral_always``), ours, not the paper's (0 in ``paper``); minus
  ``collision_penalty`` or ``departure_penalty`` (the ego's centre closer than
  ``edge_margin`` to a road edge); both end the episode.

Constants and why (``RewardConfig``): K1 = 1 makes a feature-side position worth as much
as a full step of progress; K2 = 0.5 makes a 2 m sidestep with features on both sides
cost as much; O = 3 keeps F near 0 unless the features are clearly on one side (|y_c|
> 0.5); K3 = 0.2 per m/step and K4 = 0.5 per metre make leaving a vehicle's 10 m
neighbourhood worth a step of progress over 2-3 steps; K5 = 0.2 per metre: near traffic
the paper's reward has no price for lateral motion, so a zig-zag (out 1 m, back 1 m:
T's gap terms cancel) was free and the policy drifted into one; at 0.2 it costs 0.4,
while a lateral move that keeps a gap open still earns K4 - K5 = 0.3 per metre; the
penalties (5) outweigh any 10-step gain from F, so safety comes first.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from ladfn_sumo.control.vehicle import BicycleState, SpeedConfig, bicycle_step, speed_command
from ladfn_sumo.geometry import boxes_overlap
from ladfn_sumo.simulation.vehicles import EGO_SIZE, SIZES

A_X = (1.0, 2.0, 3.0, 5.0)  # [m] forward waypoint offsets (paper)
A_Y = (-2.0, -1.0, 0.0, 1.0, 2.0)  # [m] lateral waypoint offsets (paper)
ACTIONS = tuple((ax, ay) for ax in A_X for ay in A_Y)  # 20 discrete actions
ACTION_TABLE = np.asarray(ACTIONS)  # (20, 2)
EVERY_ACTION = np.arange(len(ACTIONS))
BRAKE = ACTIONS.index((A_X[0], 0.0))  # the slowest straight waypoint: the stop check's action
VARIANTS = ("paper", "vehicle")
CAR = SIZES["car"][1:3]  # [m] length, width of a vehicle given without its size


class RewardConfig(BaseModel):
    model_config = ConfigDict(extra="forbid")

    K1: float = 1.0  # feature proximity
    K2: float = 0.5  # lateral motion when features are on both sides
    K3: float = 0.2  # per m/step of speed difference to nearby traffic
    K4: float = 0.5  # per metre of lateral gap opened to nearby traffic
    K5: float = 0.2  # per metre of lateral motion near traffic (ours; module docstring)
    lateral_always: bool = False  # K5 also when no vehicle is near
    O: int = Field(3, ge=1)  # odd power of y_c
    progress: float = 1.0  # reward of one step at the cruise speed
    collision_penalty: float = 5.0
    departure_penalty: float = 5.0
    proximity: float = Field(10.0, gt=0.0)  # [m] traffic-proximity radius (p_i)
    collision_distance: float = Field(3.0, gt=0.0)  # [m] centre to centre (paper variant)
    collision_margin: float = Field(0.5, ge=0.0)  # [m] the ego's box grows by this on every side (vehicle variant)
    edge_margin: float = Field(1.0, ge=0.0)  # [m] the ego's centre stays this far inside the edges

    def model_post_init(self, _) -> None:
        if self.O % 2 == 0:
            raise ValueError(f"O must be odd (got {self.O}) so y_c^O keeps the side")


def reward_config(variant: str, overrides: dict | None = None) -> RewardConfig:
    """The variant's reward: the ``paper`` MDP's is the paper's (K5 = 0, no lateral cost)."""
    return RewardConfig(**{**({"K5": 0.0} if variant == "paper" else {}), **(overrides or {})})


class Dynamics(BaseModel):
    """How one planner step moves the ego (module docstring: the two variants)."""

    model_config = ConfigDict(extra="forbid")

    variant: Literal["paper", "vehicle"] = "vehicle"
    step_duration: float = Field(0.4, gt=0.0)  # [s]
    tick: float = Field(0.1, gt=0.0)  # [s] the loop's (sumo.step_length)
    speed: SpeedConfig = SpeedConfig()  # the loop's speed controller
    max_lateral_slope: float = Field(0.2, gt=0.0)  # [m sideways per m forward], as planner.max_lateral_slope
    ego_length: float = Field(EGO_SIZE[1], gt=0.0)  # [m] the ego's vType
    ego_width: float = Field(EGO_SIZE[2], gt=0.0)  # [m]

    @property
    def ticks(self) -> int:
        return max(1, round(self.step_duration / self.tick))


@dataclass(frozen=True)
class PlannerState:
    """The paper's state in the RL frame (metres, metres per step), and the ego's speed."""

    x_e: float
    y_e: float
    y_c: float  # [-1, 1], + = features on the left
    edge_l: float  # Y of the left road edge (> 0)
    edge_r: float  # Y of the right road edge (< 0)
    traffic: np.ndarray = field(default_factory=lambda: np.zeros((0, 5)))  # (n, 5): x, y, v [m/step], length, width [m]
    v_e: float = 0.0  # [m/step] the ego's speed (the vehicle variant's; the paper's state has none)

    def __post_init__(self) -> None:
        traffic = np.asarray(self.traffic, dtype=float).reshape(len(self.traffic), -1) if len(self.traffic) \
            else np.zeros((0, 5))
        if traffic.shape[1] == 3:  # sizes not given: cars
            traffic = np.column_stack([traffic, np.tile(CAR, (len(traffic), 1))])
        object.__setattr__(self, "traffic", traffic)


@dataclass(frozen=True)
class Outcome:
    state: PlannerState
    rewards: dict[str, float]
    collided: bool
    departed: bool

    @property
    def reward(self) -> float:
        return float(sum(self.rewards.values()))


@dataclass(frozen=True)
class Motions:
    """One step of the ego for each of a batch of actions: where it ends, and its boxes
    at the ticks of the step (the traffic's are the same for every action)."""

    x: np.ndarray  # (m,) [m]
    y: np.ndarray  # (m,) [m]
    v: np.ndarray  # (m,) [m/step]
    ego: np.ndarray  # (m, ticks, 5) the ego's box (x, y, yaw, length, width) at the end of each tick
    traffic: np.ndarray  # (ticks, n, 5) the traffic boxes at the same instants

    def take(self, k: int) -> "Motions":
        """The batch's k-th action alone."""
        return Motions(self.x[k:k + 1], self.y[k:k + 1], self.v[k:k + 1], self.ego[k:k + 1], self.traffic)

    def state(self, before: PlannerState, k: int) -> PlannerState:
        """The state after the batch's k-th action."""
        return replace(before, x_e=float(self.x[k]), y_e=float(self.y[k]), traffic=self.traffic[-1],
                       v_e=float(self.v[k]))


def transition(state: PlannerState, action: int, dynamics: Dynamics) -> PlannerState:
    """One planner step (module docstring): the ego moves, traffic keeps its speed."""
    return motions(state, [action], dynamics).state(state, 0)


def motions(state: PlannerState, actions, dynamics: Dynamics) -> Motions:
    """The step of each action in ``actions`` (indices into ACTIONS), all at once."""
    moves = ACTION_TABLE[np.asarray(actions, dtype=int)]
    ax, ay, m = moves[:, 0], moves[:, 1], len(moves)
    size = np.tile((dynamics.ego_length, dynamics.ego_width), (m, 1))
    if dynamics.variant == "paper":  # the ego jumps to its waypoint
        x, y = state.x_e + ax, state.y_e + ay
        ego = np.column_stack([x, y, np.zeros(m), size])[:, None, :]
        return Motions(x, y, ax.copy(), ego, _advance(state.traffic, 1.0)[None])
    per_s, n = 1.0 / dynamics.step_duration, dynamics.ticks  # m/step -> m/s
    ahead, speed = np.zeros((m, n)), np.zeros(m)  # [m] each tick's distance; [m/s] at the end
    for target in np.unique(ax):  # the loop's speed controller and bicycle, tick by tick (steer 0: along X)
        car = BicycleState(0.0, 0.0, 0.0, state.v_e * per_s)
        row = []
        for _ in range(n):
            moved = bicycle_step(car, 0.0, speed_command(dynamics.speed, car.speed, target * per_s), dynamics.tick, 1.0)
            row.append(moved.x - car.x)
            car = moved
        chosen = ax == target
        ahead[chosen], speed[chosen] = row, car.speed
    slope = dynamics.max_lateral_slope
    x, y, goal = np.full(m, state.x_e), np.full(m, state.y_e), state.y_e + ay
    ego = np.zeros((m, n, 5))
    ego[:, :, 3:] = size[:, None, :]
    for k in range(n):  # sideways at most ``slope`` a metre of X
        most = slope * ahead[:, k] / math.hypot(1.0, slope)
        side = np.minimum(np.maximum(goal - y, -most), most)
        forward = np.sqrt(np.maximum(ahead[:, k] ** 2 - side**2, 0.0))
        x, y = x + forward, y + side
        ego[:, k, 0], ego[:, k, 1] = x, y
        ego[:, k, 2] = np.where(ahead[:, k] > 1e-9, np.arctan2(side, forward), 0.0)
    followed = _follow(state, dynamics)
    traffic = np.stack([_advance(followed, (k + 1) / n) for k in range(n)]) if len(followed) else np.zeros((n, 0, 5))
    return Motions(x, y, speed / per_s, ego, traffic)


def outcomes(state: PlannerState, actions, config: RewardConfig, cruise: float, dynamics: Dynamics,
             moved: Motions | None = None) -> list[Outcome]:
    """Transition and reward of one step for each action of ``actions`` (their ``motions``
    when already computed)."""
    moved = moved if moved is not None else motions(state, actions, dynamics)
    collided = _collides(moved, config, dynamics)
    departed = ~_on_road(state, moved.y, config)
    result = []
    for k in range(len(moved.x)):
        after = moved.state(state, k)
        terms = reward_terms(state, after, config, cruise, bool(collided[k]), bool(departed[k]))
        result.append(Outcome(after, terms, bool(collided[k]), bool(departed[k])))
    return result


def step(state: PlannerState, action: int, config: RewardConfig, cruise: float, dynamics: Dynamics) -> Outcome:
    """Transition and reward of one step; ``cruise`` is the reference speed a_ref [m/step]."""
    return outcomes(state, [action], config, cruise, dynamics)[0]


def safe_actions(state: PlannerState, config: RewardConfig, dynamics: Dynamics,
                 moved: Motions | None = None) -> np.ndarray:
    """(20,) bool: the actions whose next step neither collides nor leaves the road (all of
    them when none does), the same tests as ``step``'s (``moved``: every action's
    ``motions``, when already computed)."""
    moved = moved if moved is not None else motions(state, EVERY_ACTION, dynamics)
    safe = _on_road(state, moved.y, config) & ~_collides(moved, config, dynamics)
    return safe if safe.any() else np.ones(len(ACTIONS), dtype=bool)


def stoppable(state: PlannerState, action: int, config: RewardConfig, dynamics: Dynamics, steps: int) -> bool:
    """Whether, after ``action``, braking to the slowest waypoint for ``steps`` steps stays
    clear of the traffic, straight on or still moving sideways as the action did (so a
    swerve past a vehicle counts as a way out): what the one-step test cannot see, that a
    car with a lag must start braking before the last step (the runtime planner's shield)."""
    first = transition(state, action, dynamics)
    for escape in sorted({BRAKE, ACTIONS.index((A_X[0], ACTIONS[action][1]))}):
        after, clear = first, True
        for _ in range(steps):
            braking = motions(after, [escape], dynamics)
            if _collides(braking, config, dynamics)[0]:
                clear = False
                break
            after = braking.state(after, 0)
        if clear:
            return True
    return False


TERMS = ("feature", "traffic", "progress", "lateral", "collision", "departure")


def reward_terms(before: PlannerState, after: PlannerState, config: RewardConfig, cruise: float,
                 collided: bool, departed: bool) -> dict[str, float]:
    dx, dy = after.x_e - before.x_e, after.y_e - before.y_e
    near = _distances(before) <= config.proximity  # p_i
    proximity = bool(near.any())  # P
    f = feature_reward(after, dy, config)
    t = traffic_reward(before, after, dx, near, config)
    return {
        "feature": 0.0 if proximity else f,
        "traffic": t if proximity else 0.0,
        "progress": config.progress * (min(dx, cruise) - max(0.0, dx - cruise)) / cruise,
        "lateral": -config.K5 * abs(dy) if proximity or config.lateral_always else 0.0,
        "collision": -config.collision_penalty if collided else 0.0,
        "departure": -config.departure_penalty if departed else 0.0,
    }


def feature_reward(after: PlannerState, dy: float, config: RewardConfig) -> float:
    """F of the paper: K1 y_c^O yhat_e - K2 (1 - |y_c^O|) |dy|."""
    y_min, y_max = after.edge_r + config.edge_margin, after.edge_l - config.edge_margin
    y_hat = 2.0 * (after.y_e - y_min) / (y_max - y_min) - 1.0
    yc = after.y_c ** config.O
    return config.K1 * yc * y_hat - config.K2 * (1.0 - abs(yc)) * abs(dy)


def traffic_reward(before: PlannerState, after: PlannerState, dx: float, near: np.ndarray,
                   config: RewardConfig) -> float:
    """T of the paper: sum_i p_i [K3 |dx - v_i| + K4 (|y_i' - y_e'| - |y_i - y_e|)]."""
    if not near.any():
        return 0.0
    speed = np.abs(dx - before.traffic[near, 2])
    gap = np.abs(after.traffic[near, 1] - after.y_e) - np.abs(before.traffic[near, 1] - before.y_e)
    return float(np.sum(config.K3 * speed + config.K4 * gap))


def _advance(traffic: np.ndarray, fraction: float) -> np.ndarray:
    """Traffic ``fraction`` of a step on: each vehicle moves its speed along X, keeps its lane."""
    moved = traffic.copy()
    moved[:, 0] += fraction * moved[:, 2]
    return moved


KRAUSS_TAU, KRAUSS_DECEL, KRAUSS_MIN_GAP = 1.0, 4.5, 2.5  # [s], [m/s^2], [m] SUMO's defaults


def _follow(state: PlannerState, dynamics: Dynamics) -> np.ndarray:
    """The traffic with the speed of a vehicle behind the ego in its lane (lateral
    overlap) capped at Krauss's safe speed behind the ego [m/step]."""
    traffic = state.traffic.copy()
    per_s = 1.0 / dynamics.step_duration
    behind = ((traffic[:, 0] < state.x_e)
              & (np.abs(traffic[:, 1] - state.y_e) < 0.5 * (traffic[:, 4] + dynamics.ego_width)))
    for i in np.flatnonzero(behind):
        gap = state.x_e - 0.5 * dynamics.ego_length - traffic[i, 0] - 0.5 * traffic[i, 3] - KRAUSS_MIN_GAP
        lead, own = state.v_e * per_s, traffic[i, 2] * per_s
        safe = lead + (gap - lead * KRAUSS_TAU) / ((own + lead) / (2.0 * KRAUSS_DECEL) + KRAUSS_TAU)
        traffic[i, 2] = min(traffic[i, 2], max(0.0, safe) / per_s)
    return traffic


def _collides(moved: Motions, config: RewardConfig, dynamics: Dynamics) -> np.ndarray:
    """(m,) the variant's collision test over the step (module docstring), each action."""
    traffic = moved.traffic
    if traffic.shape[1] == 0:
        return np.zeros(len(moved.x), dtype=bool)
    if dynamics.variant == "paper":
        last = moved.ego[:, -1, None, :2] - traffic[-1, None, :, :2]
        return (np.hypot(last[..., 0], last[..., 1]) < config.collision_distance).any(axis=-1)
    boxes = np.concatenate([traffic[..., :2], np.zeros(traffic.shape[:2] + (1,)), traffic[..., 3:5]], axis=-1)[None]
    grown = (moved.ego + (0.0, 0.0, 0.0, 2.0 * config.collision_margin, 2.0 * config.collision_margin))[:, :, None, :]
    # only boxes whose circumscribed circles meet can overlap: the separating-axis test for those alone
    reach = 0.5 * (np.hypot(grown[..., 3], grown[..., 4]) + np.hypot(boxes[..., 3], boxes[..., 4]))
    near = (grown[..., 0] - boxes[..., 0]) ** 2 + (grown[..., 1] - boxes[..., 1]) ** 2 <= reach**2
    hit = np.zeros(near.shape, dtype=bool)
    if near.any():
        shape = near.shape + (5,)
        hit[near] = boxes_overlap(np.broadcast_to(grown, shape)[near], np.broadcast_to(boxes, shape)[near])
    return hit.any(axis=(1, 2))


def _on_road(state: PlannerState, y, config: RewardConfig):
    """Whether lateral position(s) y keep the ego's centre ``edge_margin`` inside the edges."""
    return (state.edge_r + config.edge_margin <= y) & (y <= state.edge_l - config.edge_margin)


def _distances(state: PlannerState) -> np.ndarray:
    return np.hypot(state.traffic[:, 0] - state.x_e, state.traffic[:, 1] - state.y_e)
