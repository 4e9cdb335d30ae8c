"""A 16-channel spinning LIDAR, by default the paper's Velodyne-16 in CARLA.

16 channels from -15 to +15 degrees, 300 000 points/s at 10 Hz: 1 875 azimuth columns
a sweep, 30 000 rays. Like a real sensor it spins clockwise (seen from above) from a
random phase each revolution, adds range noise (VLP-16 datasheet: +-3 cm, sigma 2 cm by
default), may drop returns, and fires each column at its own time from its own pose
(rolling shutter): a sweep taken while moving is skewed, as real sweeps are.

Each point is given in the sensor frame (x forward, y left, z up) *of its firing
instant*, with its firing time as a fraction of the sweep in [0, 1): exactly what a
driver delivers and what KISS-ICP's deskewing expects.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit
from pydantic import BaseModel, ConfigDict, Field, model_validator
from scipy.spatial.transform import Rotation

from ladfn_sumo.world.world import World


class LidarConfig(BaseModel):
    model_config = ConfigDict(extra="forbid")

    channels: int = Field(16, ge=1)  # rings, evenly spread over the vertical field of view
    fov_down: float = -15.0  # [deg]
    fov_up: float = 15.0  # [deg]
    points_per_second: int = Field(300_000, gt=0)  # 30 000 rays a sweep at 10 Hz (VLP-16)
    rate: float = Field(10.0, gt=0.0)  # [Hz] revolutions per second
    range: float = Field(45.0, gt=0.0, le=300.0)  # [m] the paper's: 45, 50, 55
    min_range: float = Field(1.0, ge=0.0)  # [m]
    noise_std: float = Field(0.02, ge=0.0)  # [m] range noise
    dropout: float = Field(0.0, ge=0.0, lt=1.0)  # chance a return is lost
    random_phase: bool = True  # random azimuth of the first column each revolution
    rolling_shutter: bool = True  # each column fired from its own pose
    mount_height: float = Field(1.8, gt=0.0)  # [m] above the ground
    mount_forward: float = 0.0  # [m] ahead of the vehicle's centre

    @model_validator(mode="after")
    def _check(self) -> "LidarConfig":
        if self.fov_down > self.fov_up:
            raise ValueError(f"fov_down ({self.fov_down}) must not exceed fov_up ({self.fov_up})")
        if self.min_range >= self.range:
            raise ValueError(f"min_range ({self.min_range}) must be below range ({self.range})")
        return self

    @property
    def columns(self) -> int:
        """Azimuth steps per revolution."""
        return int(round(self.points_per_second / self.rate / self.channels))


@dataclass(frozen=True)
class Scan:
    """One sweep: a row per return, in firing order (column by column, ring 0 first)."""

    points: np.ndarray  # (n, 3) [m] sensor frame at each point's firing instant
    ring: np.ndarray  # (n,) uint8, 0 = lowest beam
    time: np.ndarray  # (n,) float64 fraction of the sweep in [0, 1)
    label: np.ndarray  # (n,) uint8 Label
    actor: np.ndarray  # (n,) int32, index into actor_ids; -1 = static
    actor_ids: tuple[str, ...]  # SUMO ids of the vehicles this sweep saw

    def __len__(self) -> int:
        return len(self.points)

    def select(self, keep: np.ndarray) -> "Scan":
        return Scan(self.points[keep], self.ring[keep], self.time[keep], self.label[keep], self.actor[keep],
                    self.actor_ids)


class Lidar:
    def __init__(self, config: LidarConfig, world: World, rng: np.random.Generator) -> None:
        self.config = config
        self.world = world
        self.rng = rng
        self.elevations = np.radians(np.linspace(config.fov_down, config.fov_up, config.channels))
        self.column_time = np.arange(config.columns) / config.columns  # [0, 1)
        # What does not change between sweeps: each column's azimuth step (clockwise from
        # above), the beams' elevations, and each ray's ring and firing time.
        step = -2.0 * np.pi * self.column_time
        self._column_cos, self._column_sin = np.cos(step), np.sin(step)
        self._ring = np.tile(np.arange(config.channels, dtype=np.uint8), config.columns)
        self._time = np.repeat(self.column_time, config.channels)

    def mount(self) -> np.ndarray:
        """Sensor pose in the vehicle frame (vehicle origin: box centre on the ground)."""
        pose = np.eye(4)
        pose[:3, 3] = (self.config.mount_forward, 0.0, self.config.mount_height)
        return pose

    def local_directions(self, phase: float) -> np.ndarray:
        """(columns, channels, 3) unit ray directions in the sensor frame."""
        return _local_directions(np.cos(phase), np.sin(phase), self._column_cos, self._column_sin, self.elevations)

    def scan(self, start: np.ndarray, end: np.ndarray) -> Scan:
        """One sweep fired while the sensor moves from world pose ``start`` to ``end``."""
        cfg = self.config
        phase = self.rng.uniform(0.0, 2.0 * np.pi) if cfg.random_phase else 0.0
        local = self.local_directions(phase)
        if cfg.rolling_shutter:  # slerp: the start rotation turned by a growing part of the turn
            turn = Rotation.from_matrix(start[:3, :3].T @ end[:3, :3]).as_rotvec()
            origins, directions = _world_rays(local, self.column_time, start, turn, end[:3, 3] - start[:3, 3])
        else:
            origins, directions = _world_rays(local, np.ones(len(self.column_time)), end, np.zeros(3), np.zeros(3))
        hits = self.world.cast(origins, directions, cfg.range)
        noise = self.rng.normal(0.0, cfg.noise_std, len(hits.distance))
        lost = self.rng.random(len(hits.distance)) < cfg.dropout if cfg.dropout > 0 \
            else np.zeros(len(noise), dtype=bool)
        keep, points = _returns(local.reshape(-1, 3), hits.distance, noise, lost, cfg.min_range)
        return Scan(points, self._ring[keep], self._time[keep], hits.label[keep], hits.actor[keep], hits.actor_ids)


@njit(cache=True)
def _local_directions(cos_phase, sin_phase, column_cos, column_sin, elevations):
    out = np.empty((len(column_cos), len(elevations), 3))
    for k in range(len(column_cos)):
        ca = cos_phase * column_cos[k] - sin_phase * column_sin[k]  # cos(phase + step_k)
        sa = sin_phase * column_cos[k] + cos_phase * column_sin[k]
        for j in range(len(elevations)):
            ce, se = np.cos(elevations[j]), np.sin(elevations[j])
            out[k, j, 0], out[k, j, 1], out[k, j, 2] = ca * ce, sa * ce, se
    return out


@njit(cache=True)
def _world_rays(local, fraction, start, turn, travel):
    """World origin and direction of every ray: column k fires from the start pose turned
    by ``fraction[k]`` of ``turn`` (a rotation vector in the start frame) and moved by
    that fraction of ``travel`` (world frame)."""
    columns, channels = local.shape[0], local.shape[1]
    origins = np.empty((columns * channels, 3))
    directions = np.empty((columns * channels, 3))
    angle = np.sqrt(turn[0] ** 2 + turn[1] ** 2 + turn[2] ** 2)
    kx, ky, kz = 0.0, 0.0, 1.0
    if angle > 1e-12:
        kx, ky, kz = turn[0] / angle, turn[1] / angle, turn[2] / angle
    rot = np.empty((3, 3))
    for c in range(columns):
        f = fraction[c]
        co, si = np.cos(f * angle), np.sin(f * angle)
        v = 1.0 - co  # Rodrigues, R = I cos + [k]x sin + k k^T (1 - cos); then start R
        turned = np.array([[co + kx * kx * v, kx * ky * v - kz * si, kx * kz * v + ky * si],
                           [ky * kx * v + kz * si, co + ky * ky * v, ky * kz * v - kx * si],
                           [kz * kx * v - ky * si, kz * ky * v + kx * si, co + kz * kz * v]])
        for i in range(3):
            for j in range(3):
                rot[i, j] = start[i, 0] * turned[0, j] + start[i, 1] * turned[1, j] + start[i, 2] * turned[2, j]
        for ch in range(channels):
            r = c * channels + ch
            dx, dy, dz = local[c, ch, 0], local[c, ch, 1], local[c, ch, 2]
            for i in range(3):
                directions[r, i] = rot[i, 0] * dx + rot[i, 1] * dy + rot[i, 2] * dz
                origins[r, i] = start[i, 3] + f * travel[i]
    return origins, directions


@njit(cache=True)
def _returns(local, distance, noise, lost, min_range):
    """Which rays return (hit, beyond ``min_range`` after noise, not lost) and their points
    in the sensor frame of their firing instants."""
    keep = np.empty(len(distance), dtype=np.bool_)
    n = 0
    for i in range(len(distance)):
        d = distance[i] + noise[i]
        keep[i] = np.isfinite(d) and d > min_range and not lost[i]
        n += keep[i]
    points = np.empty((n, 3))
    j = 0
    for i in range(len(distance)):
        if keep[i]:
            d = distance[i] + noise[i]
            points[j, 0], points[j, 1], points[j, 2] = local[i, 0] * d, local[i, 1] * d, local[i, 2] * d
            j += 1
    return keep, points
