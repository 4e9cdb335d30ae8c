"""LOAM's scan-to-map registration in compiled code: deskew, residual rows (plane features
to planes, edge features to lines) and robust Gauss-Newton on fixed pairs.

A point-to-plane residual is r = n . (p - q); a point-to-line distance is two such rows,
along two normals of the line through the point. A step is a left perturbation about a
centre c (the sensor's position), T <- [exp(w), v] about c, so rotation and translation
stay decoupled however far the ego has driven: d r / d(w, v) = ((p - c) x n, n).
Sums run sequentially in a fixed order, so a seed's run is the same bit for bit.
"""

from __future__ import annotations

import numpy as np
from numba import njit

# Which of (rx, ry, rz, tx, ty, tz) a row may move: LeGO-LOAM's split of the ground; with the
# graph holding roll and pitch (loam.graph.lidar_tilt off), the same without them.
ALL, VERTICAL = 0, 1  # all six; roll, pitch and z
TILT_HELD = {ALL: 2, VERTICAL: 3}  # yaw and translation; z
_MASKS = np.array([[1, 1, 1, 1, 1, 1], [1, 1, 0, 0, 0, 1], [0, 0, 1, 1, 1, 1], [0, 0, 0, 0, 0, 1]], dtype=np.float64)


@njit(cache=True)
def rotation(w):
    """Rodrigues: the rotation matrix of rotation vector ``w``."""
    angle = np.sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2])
    if angle < 1e-12:
        return np.eye(3)
    k = w / angle
    kx = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + np.sin(angle) * kx + (1.0 - np.cos(angle)) * (kx @ kx)


@njit(cache=True)
def deskew_to_world(points, times, rotvec, trans, pose):
    """Each point moved to the sweep's last instant for a sensor that moved by (rotvec,
    trans) over the sweep (translation linear, rotation slerped, as the LIDAR fires), then
    placed with ``pose``: p_end = R_m^T (R(t w) p + (t - 1) t_m), out = pose p_end."""
    m = np.ascontiguousarray(pose[:3, :3]) @ np.ascontiguousarray(rotation(rotvec).T)  # pose R_m^T at once
    angle = np.sqrt(rotvec[0] ** 2 + rotvec[1] ** 2 + rotvec[2] ** 2)
    kx, ky, kz = 0.0, 0.0, 1.0
    if angle > 1e-12:
        kx, ky, kz = rotvec[0] / angle, rotvec[1] / angle, rotvec[2] / angle
    out = np.empty_like(points)
    for i in range(len(points)):
        t = times[i]
        px, py, pz = points[i, 0], points[i, 1], points[i, 2]
        # Rodrigues: R(t w) p = p cos + (k x p) sin + k (k . p)(1 - cos)
        c, s = np.cos(t * angle), np.sin(t * angle)
        kp = kx * px + ky * py + kz * pz
        qx = px * c + (ky * pz - kz * py) * s + kx * kp * (1.0 - c) + (t - 1.0) * trans[0]
        qy = py * c + (kz * px - kx * pz) * s + ky * kp * (1.0 - c) + (t - 1.0) * trans[1]
        qz = pz * c + (kx * py - ky * px) * s + kz * kp * (1.0 - c) + (t - 1.0) * trans[2]
        out[i, 0] = m[0, 0] * qx + m[0, 1] * qy + m[0, 2] * qz + pose[0, 3]
        out[i, 1] = m[1, 0] * qx + m[1, 1] * qy + m[1, 2] * qz + pose[1, 3]
        out[i, 2] = m[2, 0] * qx + m[2, 1] * qy + m[2, 2] * qz + pose[2, 3]
    return out


@njit(cache=True)
def plane_rows(world, ids, map_points, map_axis):
    """(point, foot, normal) of each paired plane feature (``ids`` >= 0)."""
    n = 0
    for k in range(len(ids)):
        n += ids[k] >= 0
    src, foot, normal = np.empty((n, 3)), np.empty((n, 3)), np.empty((n, 3))
    j = 0
    for k in range(len(ids)):
        if ids[k] >= 0:
            src[j], foot[j], normal[j] = world[k], map_points[ids[k]], map_axis[ids[k]]
            j += 1
    return src, foot, normal


@njit(cache=True)
def line_rows(world, ids, map_points, map_axis):
    """Two rows (point, foot, normal) per paired edge feature: its distance to the line
    through the map point along the map point's direction."""
    m = 2 * len(ids)
    src, foot, normal = np.empty((m, 3)), np.empty((m, 3)), np.empty((m, 3))
    j = 0
    for k in range(len(ids)):
        if ids[k] < 0:
            continue
        p, q, a = world[k], map_points[ids[k]], map_axis[ids[k]]
        n1 = np.cross(a, p - q)
        length = np.sqrt(n1 @ n1)
        if length < 1e-9:
            continue
        n1 /= length
        src[j], foot[j], normal[j] = p, q, n1
        src[j + 1], foot[j + 1], normal[j + 1] = p, q, np.cross(a, n1)
        j += 2
    return src[:j], foot[:j], normal[:j]


@njit(cache=True)
def _weight(r, k):
    """IRLS weight of residual r: Tukey's biweight, 0 beyond k (Huber's, A-LOAM's, keeps
    every wrong pair pulling: it drifted 1.5-8 % of distance here, docs/odometry.md)."""
    if abs(r) >= k:
        return 0.0
    u = 1.0 - (r / k) ** 2
    return u * u


@njit(cache=True)
def _step(src, foot, normal, group, centre, k, prior, offset):
    """One robust Gauss-Newton step of the deskewed sweep as a rigid cloud, zeros when
    singular: the rotation and translation (about ``centre``) of its pose. A degree of
    freedom that no row may move stays put.

    ``prior``: the information of a prior on the pose (6x6, as the rows' coordinates; zeros:
    none) and ``offset`` the pose's difference from it, added to the normal equations; a
    degree of freedom that neither the rows nor the prior move stays put."""
    hee, ge, _, _, rows = _normal_equations(src, foot, normal, group, centre, k)
    step = np.zeros(6)
    if rows < 10:
        return step
    moved = np.zeros(6, dtype=np.bool_)
    for a in range(6):
        for c in range(a):
            hee[a, c] = hee[c, a]
    for a in range(6):
        moved[a] = hee[a, a] != 0.0 or prior[a, a] != 0.0
    for a in range(6):
        for c in range(6):
            hee[a, c] += prior[a, c]
            ge[a] += prior[a, c] * offset[c]
    for a in range(6):
        if not moved[a]:
            hee[a, a] = 1.0
    if np.linalg.matrix_rank(hee) == 6:
        step[:] = -np.linalg.solve(hee, ge)
    return step


@njit(cache=True)
def information(src, foot, normal, group, centre, k):
    """The rows' normal-equation matrix and gradient at the pose they were placed with:
    J^T W J and J^T W r over (rotation about ``centre``, translation), world axes, each row
    weighted by Tukey's kernel of width ``k`` (a degree of freedom no row may move gets
    nothing), and the weighted residuals' sum of squares, the weights' sum and the rows
    counted — the registration's cost, linearised, up to the residuals' variance (``loam``'s
    fused mode)."""
    hee, ge, squares, weights, rows = _normal_equations(src, foot, normal, group, centre, k)
    for a in range(6):
        for c in range(a):
            hee[a, c] = hee[c, a]
    return hee, ge, squares, weights, rows


@njit(cache=True, inline="always")
def _normal_equations(src, foot, normal, group, centre, k):
    """The robust rows' J^T W J (its upper triangle) and J^T W r over (rotation about
    ``centre``, translation), each row masked to the degrees of freedom its group may move;
    the weighted residuals' sum of squares, the weights' sum and the rows with a weight."""
    hee, ge = np.zeros((6, 6)), np.zeros(6)
    jac = np.empty(6)
    squares, weights, rows = 0.0, 0.0, 0
    for i in range(len(src)):
        n = normal[i]
        r = n[0] * (src[i, 0] - foot[i, 0]) + n[1] * (src[i, 1] - foot[i, 1]) + n[2] * (src[i, 2] - foot[i, 2])
        w = _weight(r, k)
        if w == 0.0:
            continue
        rows += 1
        squares += w * r * r
        weights += w
        a0, a1, a2 = src[i, 0] - centre[0], src[i, 1] - centre[1], src[i, 2] - centre[2]
        jac[0], jac[1], jac[2] = a1 * n[2] - a2 * n[1], a2 * n[0] - a0 * n[2], a0 * n[1] - a1 * n[0]  # a x n
        jac[3], jac[4], jac[5] = n[0], n[1], n[2]
        for a in range(6):
            jac[a] *= _MASKS[group[i], a]
        for a in range(6):
            ge[a] += w * r * jac[a]
            for c in range(a, 6):
                hee[a, c] += w * jac[a] * jac[c]
    return hee, ge, squares, weights, rows


@njit(cache=True, inline="always")
def _move(p, centre, wx, wy, wz, vx, vy, vz):
    """p <- c + R(w) (p - c) + v in place, Rodrigues without allocating."""
    angle = np.sqrt(wx * wx + wy * wy + wz * wz)
    ax, ay, az = p[0] - centre[0], p[1] - centre[1], p[2] - centre[2]
    if angle > 1e-15:
        kx, ky, kz = wx / angle, wy / angle, wz / angle
        c, s = np.cos(angle), np.sin(angle)
        kp = (kx * ax + ky * ay + kz * az) * (1.0 - c)
        ax, ay, az = (ax * c + (ky * az - kz * ay) * s + kx * kp, ay * c + (kz * ax - kx * az) * s + ky * kp,
                      az * c + (kx * ay - ky * ax) * s + kz * kp)
    p[0], p[1], p[2] = centre[0] + ax + vx, centre[1] + ay + vy, centre[2] + az + vz


@njit(cache=True)
def _about(rot, shift, centre, pose):
    """``pose`` turned by ``rot`` about ``centre`` and shifted by ``shift``."""
    out = pose.copy()
    out[:3, :3] = rot @ np.ascontiguousarray(pose[:3, :3])
    out[:3, 3] = centre + rot @ (pose[:3, 3] - centre) + shift
    return out


@njit(cache=True)
def solve_pairs(src, foot, normal, group, begin, end, k, steps, converged):
    """Gauss-Newton on fixed pairs for the sweep's last pose ``end`` (4x4), with which the
    deskewed features in ``src`` were placed: up to ``steps`` robust steps, until one is
    below ``converged`` [m, rad]. The sweep's first pose ``begin`` is held; it is
    re-expressed about the centre with each step, as the poses were when the estimator's
    figures were published (to the last bit). Returns both poses."""
    return solve_pairs_with_prior(src, foot, normal, group, begin, end, k, steps, converged, np.zeros((6, 6)), end)


@njit(cache=True)
def solve_pairs_with_prior(src, foot, normal, group, begin, end, k, steps, converged, prior, mean):
    """``solve_pairs`` with a prior on the end pose: ``mean`` (4x4) with information ``prior``
    (6x6 over rotation about the sensor and translation, world axes) — the maximum a
    posteriori registration of an iterated filter (FAST-LIO: Xu & Zhang, RA-L 2021), where
    a direction no row pins keeps the prediction's word instead of running off."""
    points = src.copy()
    centre = end[:3, 3].copy()
    held, still = np.eye(3), np.zeros(3)
    offset = np.zeros(6)
    for _ in range(steps):
        turn = np.ascontiguousarray(end[:3, :3]) @ np.ascontiguousarray(mean[:3, :3]).T  # small: its skew part
        offset[0], offset[1], offset[2] = 0.5 * (turn[2, 1] - turn[1, 2]), 0.5 * (turn[0, 2] - turn[2, 0]), \
            0.5 * (turn[1, 0] - turn[0, 1])
        offset[3], offset[4], offset[5] = end[0, 3] - mean[0, 3], end[1, 3] - mean[1, 3], end[2, 3] - mean[2, 3]
        d = _step(points, foot, normal, group, centre, k, prior, offset)
        for i in range(len(points)):
            _move(points[i], centre, d[0], d[1], d[2], d[3], d[4], d[5])
        begin = _about(held, still, centre, begin)
        end = _about(rotation(d[0:3]), d[3:6], centre, end)
        if np.abs(d).max() < converged:
            break
    return begin, end
