"""LOAM edge and planar features, as A-LOAM's ``scanRegistration`` computes them for a
16-line sensor (Zhang & Singh, "LOAM: Lidar Odometry and Mapping in Real-time", RSS
2014; A-LOAM by Qin & Cao), with LOAM's rejection of occluded and parallel-beam points.

Per ring, in firing order: curvature c_i = ||sum_{j=i-5..i+5, j!=i} p_j - 10 p_i||^2;
the ring is cut into 6 sectors; in each, the points with c > 0.1 are taken as edges,
largest first (2 sharp, up to 20 less sharp), those with c < 0.1 as planes, smallest
first (4 flat), and after each pick its +-5 neighbours are suppressed unless a gap
(squared step > 0.05 m^2) separates them. Every point not an edge is "less flat".

``y_c`` (the paper's feature centroid): the mean lateral position Y of the less-sharp
edges in the RL frame, divided by the road's half width where the ego is (the paper's
+-1 is "towards the end of the road"; ``run.yc_scale`` sets another scale) and clipped
to [-1, 1]. Positive = left, as Y is; the paper's reward only needs y_c and y_e to share
a convention.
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


@njit(cache=True)
def curvature(ring: np.ndarray) -> np.ndarray:
    """LOAM curvature of each point of one ring (nan within 5 of the ends)."""
    n = len(ring)
    out = np.full(n, np.nan)
    for i in range(HALF_WINDOW, n - HALF_WINDOW):
        dx, dy, dz = 0.0, 0.0, 0.0
        for j in range(i - HALF_WINDOW, i + HALF_WINDOW + 1):
            dx += ring[j, 0]
            dy += ring[j, 1]
            dz += ring[j, 2]
        k = 2 * HALF_WINDOW + 1  # the sum without p_i, minus 10 p_i
        dx, dy, dz = dx - k * ring[i, 0], dy - k * ring[i, 1], dz - k * ring[i, 2]
        out[i] = dx * dx + dy * dy + dz * dz
    return out


@njit(cache=True)
def unreliable(ring: np.ndarray) -> np.ndarray:
    """LOAM's rejected points: the near side of an occlusion edge and points on
    surfaces nearly parallel to the beam."""
    n = len(ring)
    bad = np.zeros(n, dtype=np.bool_)
    if n < 2 * HALF_WINDOW + 2:
        return bad
    depth = np.sqrt(ring[:, 0] ** 2 + ring[:, 1] ** 2 + ring[:, 2] ** 2)
    step2 = np.empty(n - 1)  # |p_{i+1} - p_i|^2
    for i in range(n - 1):
        step2[i] = ((ring[i + 1, 0] - ring[i, 0]) ** 2 + (ring[i + 1, 1] - ring[i, 1]) ** 2
                    + (ring[i + 1, 2] - ring[i, 2]) ** 2)
    for i in range(HALF_WINDOW, n - HALF_WINDOW - 1):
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
    for i in range(n):
        before = step2[i - 1] if i > 0 else np.inf
        after = step2[i] if i < n - 1 else np.inf
        if after > 2e-4 * depth[i] ** 2 and before > 2e-4 * depth[i] ** 2:
            bad[i] = True
    return bad


def extract(points: np.ndarray, ring: np.ndarray) -> Features:
    """Edge and planar features of a sweep whose points are in firing order."""
    order = np.argsort(ring, kind="stable")  # each ring's points, still in firing order
    bounds = np.searchsorted(ring[order], np.arange(int(ring.max()) + 2 if len(ring) else 1))
    label = _label_rings(np.ascontiguousarray(points[order], dtype=np.float64), bounds)
    pick = {name: order[test(label)] for name, test in (  # grouped by ring, as A-LOAM's clouds
        ("sharp", lambda l: l == 2), ("less_sharp", lambda l: (l == 1) | (l == 2)),
        ("flat", lambda l: l == -1), ("less_flat", lambda l: (l == -1) | (l == 0)))}
    return Features(**pick)


@njit(cache=True)
def _label_rings(points, bounds):
    """Per point: 2 sharp, 1 less sharp, -1 flat, 0 less flat, -2 neither (too close to a
    ring's ends); ``points`` sorted by ring, ring r in [bounds[r], bounds[r + 1])."""
    label = np.full(len(points), -2, dtype=np.int8)
    for r in range(len(bounds) - 1):
        ring = points[bounds[r]:bounds[r + 1]]
        start, end = HALF_WINDOW, len(ring) - HALF_WINDOW  # [start, end) has a curvature
        if end - start < SECTORS:
            continue
        c = curvature(ring)
        picked = unreliable(ring)
        step2 = np.full(len(ring), np.inf)
        for i in range(len(ring) - 1):
            step2[i] = ((ring[i + 1, 0] - ring[i, 0]) ** 2 + (ring[i + 1, 1] - ring[i, 1]) ** 2
                        + (ring[i + 1, 2] - ring[i, 2]) ** 2)
        for i in range(len(ring)):
            if np.isnan(c[i]):
                picked[i] = True
                c[i] = 0.0
        found = _select(c, picked, step2, start, end)
        for i in range(start, end):
            label[bounds[r] + i] = found[i]
    return label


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


def ground_mask(points: np.ndarray, ring: np.ndarray, columns: int, ground_rings: int,
                max_slope: float = np.radians(10.0)) -> np.ndarray:
    """LeGO-LOAM's ground segmentation (Shan & Englot, IROS 2018): in each column of the
    range image, two returns of consecutive beams among the lowest ``ground_rings`` are
    ground when the line between them rises less than ``max_slope`` [rad]."""
    azimuth = np.arctan2(points[:, 1], points[:, 0]) % (2.0 * np.pi)
    column = np.rint(azimuth * (columns / (2.0 * np.pi))).astype(np.int64) % columns
    return _ground(points, ring.astype(np.int64), column, columns, ground_rings, np.tan(max_slope))


@njit(cache=True)
def _ground(points, ring, column, columns, ground_rings, max_tan):
    image = np.full((columns, ground_rings + 1), -1, dtype=np.int64)
    for i in range(len(points)):
        if ring[i] <= ground_rings:
            image[column[i], ring[i]] = i
    mask = np.zeros(len(points), dtype=np.bool_)
    for c in range(columns):
        for r in range(ground_rings):
            lower, upper = image[c, r], image[c, r + 1]
            if lower < 0 or upper < 0:
                continue
            d = points[upper] - points[lower]
            if abs(d[2]) <= max_tan * np.sqrt(d[0] * d[0] + d[1] * d[1]):
                mask[lower] = True
                mask[upper] = True
    return mask
