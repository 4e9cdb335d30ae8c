"""The planner's observation vector, shared by the environment (``env.py``) and the
runtime planner without importing highway-env (the environment module's weight):

    x_e / 50 m, y_e / 10 m, y_c, edge_l / 10 m, edge_r / 10 m, k / duration,
    per slot (nearest vehicles first): presence, (x_i - x_e) / 25 m, (y_i - y_e) / 10 m, v_i / 5 m/step

normalised for the network and clipped to [-1, 1] (see ``env.py``).
"""

from __future__ import annotations

import numpy as np

from ladfn_sumo.planning.mdp import PlannerState

EPISODE_STEPS = 10  # the paper's planner steps an episode
X_SCALE, Y_SCALE, V_SCALE = 50.0, 10.0, 5.0  # [m], [m], [m/step]
REL_X_SCALE = 25.0  # [m] traffic ahead/behind the ego
HEAD = 6  # observation entries before the traffic slots


def observation_size(slots: int) -> int:
    return HEAD + 4 * slots


def encode(state: PlannerState, slots: int, step: int, duration: int) -> np.ndarray:
    """The observation vector of a state ``step`` steps into an episode of ``duration``
    (see module docstring)."""
    elapsed = min(step / duration, 1.0)
    head = [state.x_e / X_SCALE, state.y_e / Y_SCALE, state.y_c, state.edge_l / Y_SCALE, state.edge_r / Y_SCALE, elapsed]
    rel = state.traffic[:, :2] - (state.x_e, state.y_e)
    order = np.argsort(np.hypot(rel[:, 0], rel[:, 1]))[:slots]
    slot = np.zeros((slots, 4))
    for k, i in enumerate(order):
        slot[k] = (1.0, rel[i, 0] / REL_X_SCALE, rel[i, 1] / Y_SCALE, state.traffic[i, 2] / V_SCALE)
    return np.clip(np.r_[head, slot.ravel()], -1.0, 1.0).astype(np.float32)
