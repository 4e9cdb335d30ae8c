"""LOAM edge and planar features, as A-LOAM's ``scanRegistration`` computes them for a
16-line sensor (Zhang & Singh, "LOAM: Lidar Odometry and Mapping in Real-time", RSS
2014; A-LOAM by Qin & Cao), with LOAM's rejection of occluded and parallel-beam points.

Per ring, in firing order: curvature c_i = ||sum_{j=i-5..i+5, j!=i} p_j - 10 p_i||^2;
the ring is cut into 6 sectors; in each, the points with c > 0.1 are taken as edges,
largest first (2 sharp, up to 20 less sharp), those with c < 0.1 as planes, smallest
first (4 flat), and after each pick its +-5 neighbours are suppressed unless a gap
(squared step > 0.05 m^2) separates them. Every point not an edge is "less flat".

``y_c`` (the paper's feature centroid): the mean lateral position Y of the less-sharp
edges in the RL frame, divided by ``yc_scale`` (10 m: about where the facades of a
three-lane street stand) and clipped to [-1, 1]. Positive = left, as Y is; the
paper's reward only needs y_c and y_e to share a convention.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

CURVATURE_THRESHOLD = 0.1
SECTORS = 6
SHARP, LESS_SHARP, FLAT = 2, 20, 4
HALF_WINDOW = 5
GAP2 = 0.05  # [m^2] consecutive points further apart than this are not neighbours


@dataclass(frozen=True)
class Features:
    """Indices into the points the features were computed from."""

    sharp: np.ndarray
    less_sharp: np.ndarray
    flat: np.ndarray
    less_flat: np.ndarray


def curvature(ring: np.ndarray) -> np.ndarray:
    """LOAM curvature of each point of one ring (nan within 5 of the ends)."""
    out = np.full(len(ring), np.nan)
    if len(ring) <= 2 * HALF_WINDOW:
        return out
    cumulative = np.vstack([np.zeros(3), np.cumsum(ring, axis=0)])
    window = cumulative[2 * HALF_WINDOW + 1:] - cumulative[: -2 * HALF_WINDOW - 1]
    centre = ring[HALF_WINDOW:-HALF_WINDOW]
    diff = window - (2 * HALF_WINDOW + 1) * centre  # the sum without p_i, minus 10 p_i
    out[HALF_WINDOW:-HALF_WINDOW] = np.einsum("ij,ij->i", diff, diff)
    return out


def unreliable(ring: np.ndarray) -> np.ndarray:
    """LOAM's rejected points: the near side of an occlusion edge and points on
    surfaces nearly parallel to the beam."""
    if len(ring) < 2 * HALF_WINDOW + 2:
        return np.zeros(len(ring), dtype=bool)
    depth = np.linalg.norm(ring, axis=1)
    step = ring[1:] - ring[:-1]
    step2 = np.einsum("ij,ij->i", step, step)  # |p_{i+1} - p_i|^2
    bad = _occluded(ring, depth, step2)
    before = np.r_[np.inf, step2]  # |p_i - p_{i-1}|^2
    after = np.r_[step2, np.inf]
    return bad | ((after > 2e-4 * depth**2) & (before > 2e-4 * depth**2))


@njit(cache=True)
def _occluded(ring, depth, step2):
    bad = np.zeros(len(ring), dtype=np.bool_)
    for i in range(HALF_WINDOW, len(ring) - HALF_WINDOW - 1):
        if step2[i] <= 0.1:
            continue
        d1, d2 = depth[i], depth[i + 1]
        if d1 > d2:  # i lies behind i+1: the points before i are about to be occluded
            gap = np.sqrt(np.sum((ring[i + 1] - ring[i] * d2 / d1) ** 2)) / d2
            if gap < 0.1:
                bad[i - HALF_WINDOW: i + 1] = True
        else:
            gap = np.sqrt(np.sum((ring[i + 1] * d1 / d2 - ring[i]) ** 2)) / d1
            if gap < 0.1:
                bad[i + 1: i + HALF_WINDOW + 2] = True
    return bad


def extract(points: np.ndarray, ring: np.ndarray) -> Features:
    """Edge and planar features of a sweep whose points are in firing order."""
    picks: dict[str, list[np.ndarray]] = {"sharp": [], "less_sharp": [], "flat": [], "less_flat": []}
    for r in np.unique(ring):
        index = np.flatnonzero(ring == r)
        for name, chosen in _ring_features(points[index]).items():
            picks[name].append(index[chosen])
    return Features(**{k: np.concatenate(v) if v else np.zeros(0, dtype=np.int64) for k, v in picks.items()})


def _ring_features(ring: np.ndarray) -> dict[str, np.ndarray]:
    start, end = HALF_WINDOW, len(ring) - HALF_WINDOW  # [start, end) has a curvature
    if end - start < SECTORS:
        empty = np.zeros(0, dtype=np.int64)
        return {"sharp": empty, "less_sharp": empty, "flat": empty, "less_flat": empty}
    c = curvature(ring)
    picked = unreliable(ring) | np.isnan(c)
    step2 = np.r_[np.einsum("ij,ij->i", np.diff(ring, axis=0), np.diff(ring, axis=0)), np.inf]
    label = _select(np.nan_to_num(c), picked, step2, start, end)
    valid = np.zeros(len(ring), dtype=bool)
    valid[start:end] = True
    return {
        "sharp": np.flatnonzero(label == 2),
        "less_sharp": np.flatnonzero(label >= 1),
        "flat": np.flatnonzero(label == -1),
        "less_flat": np.flatnonzero(valid & (label <= 0)),
    }


@njit(cache=True)
def _select(c, picked, step2, start, end):
    """A-LOAM's greedy picks per sector: 2 sharp / 20 less-sharp edges, largest
    curvature first, 4 flat planes, smallest first, each pick suppressing its
    neighbours. Labels: 2 sharp, 1 less sharp, -1 flat, 0 other."""
    label = np.zeros(len(c), dtype=np.int8)
    for j in range(SECTORS):
        sp = start + (end - start) * j // SECTORS
        ep = start + (end - start) * (j + 1) // SECTORS
        order = sp + np.argsort(c[sp:ep], kind="mergesort")
        count = 0
        for k in range(len(order) - 1, -1, -1):  # largest curvature first
            i = order[k]
            if c[i] <= CURVATURE_THRESHOLD or count >= LESS_SHARP:
                break
            if picked[i]:
                continue
            count += 1
            label[i] = 2 if count <= SHARP else 1
            _suppress(picked, step2, i)
        count = 0
        for k in range(len(order)):  # smallest curvature first
            i = order[k]
            if c[i] >= CURVATURE_THRESHOLD or count >= FLAT:
                break
            if picked[i]:
                continue
            count += 1
            label[i] = -1
            _suppress(picked, step2, i)
    return label


@njit(cache=True)
def _suppress(picked, step2, i):
    """Mark i and its neighbours up to 5 on each side picked, stopping at a gap."""
    picked[i] = True
    for l in range(1, HALF_WINDOW + 1):
        if i + l >= len(picked) or step2[i + l - 1] > GAP2:
            break
        picked[i + l] = True
    for l in range(1, HALF_WINDOW + 1):
        if i - l < 0 or step2[i - l] > GAP2:
            break
        picked[i - l] = True


def feature_centroid(lateral: np.ndarray, scale: float) -> float:
    """y_c: mean lateral position [m] of the less-sharp edges, scaled and clipped to [-1, 1]."""
    if len(lateral) == 0:
        return 0.0
    return float(np.clip(np.mean(lateral) / scale, -1.0, 1.0))
