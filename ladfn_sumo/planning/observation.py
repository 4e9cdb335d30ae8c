"""The planner's observation vector, shared by the environment (``env.py``) and the
runtime planner without importing highway-env (the environment module's weight):

    x_e / 50 m, y_e / 10 m, y_c, edge_l / 10 m, edge_r / 10 m, k / duration,
    [vehicle variant: v_e / 5 m/step,]
    per slot (nearest vehicles first): presence, (x_i - x_e) / 25 m, (y_i - y_e) / 10 m, v_i / 5 m/step
    [, vehicle variant: length_i / 10 m]

normalised for the network and clipped to [-1, 1] (see ``env.py``). The ``paper``
variant observes the paper's state; the ``vehicle`` variant adds the ego's speed and the
vehicles' lengths, which its dynamics and box collisions depend on.
"""

from __future__ import annotations

import numpy as np

from ladfn_sumo.planning.mdp import PlannerState

EPISODE_STEPS = 10  # the paper's planner steps an episode
X_SCALE, Y_SCALE, V_SCALE = 50.0, 10.0, 5.0  # [m], [m], [m/step]
REL_X_SCALE = 25.0  # [m] traffic ahead/behind the ego
LENGTH_SCALE = 10.0  # [m]


def observation_size(slots: int, variant: str = "vehicle") -> int:
    return 6 + 4 * slots if variant == "paper" else 7 + 5 * slots


def encode(state: PlannerState, slots: int, step: int, duration: int, variant: str = "vehicle") -> np.ndarray:
    """The observation vector of a state ``step`` steps into an episode of ``duration``
    (see module docstring)."""
    vehicle = variant != "paper"
    elapsed = min(step / duration, 1.0)
    head = [state.x_e / X_SCALE, state.y_e / Y_SCALE, state.y_c, state.edge_l / Y_SCALE, state.edge_r / Y_SCALE,
            elapsed]
    if vehicle:
        head.append(state.v_e / V_SCALE)
    rel = state.traffic[:, :2] - (state.x_e, state.y_e)
    order = np.argsort(np.hypot(rel[:, 0], rel[:, 1]))[:slots]
    slot = np.zeros((slots, 5 if vehicle else 4))
    for k, i in enumerate(order):
        entry = (1.0, rel[i, 0] / REL_X_SCALE, rel[i, 1] / Y_SCALE, state.traffic[i, 2] / V_SCALE)
        slot[k] = entry + ((state.traffic[i, 3] / LENGTH_SCALE,) if vehicle else ())
    return np.clip(np.r_[head, slot.ravel()], -1.0, 1.0).astype(np.float32)
