"""Rigid transforms as 4x4 matrices (world <- body), the one pose type between stages."""

from __future__ import annotations

import math

import numpy as np


def planar_pose(x: float, y: float, yaw: float, z: float = 0.0) -> np.ndarray:
    """4x4 pose of a body at (x, y, z) heading ``yaw`` [rad] about z."""
    c, s = math.cos(yaw), math.sin(yaw)
    pose = np.eye(4)
    pose[:2, :2] = [[c, -s], [s, c]]
    pose[:3, 3] = (x, y, z)
    return pose


def yaw_of(pose: np.ndarray) -> float:
    """Heading [rad] of a pose's x axis in the horizontal plane."""
    return math.atan2(pose[1, 0], pose[0, 0])


def invert(pose: np.ndarray) -> np.ndarray:
    """Inverse of a rigid transform, without a general matrix inverse."""
    out = np.eye(4)
    out[:3, :3] = pose[:3, :3].T
    out[:3, 3] = -pose[:3, :3].T @ pose[:3, 3]
    return out


def transform_points(pose: np.ndarray, points: np.ndarray) -> np.ndarray:
    return points @ pose[:3, :3].T + pose[:3, 3]
