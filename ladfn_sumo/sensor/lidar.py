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
from pydantic import BaseModel, ConfigDict, Field, model_validator
from scipy.spatial.transform import Rotation

from ladfn_sumo.world.world import World


class LidarConfig(BaseModel):
    model_config = ConfigDict(extra="forbid")

    channels: int = Field(16, ge=1)
    fov_down: float = -15.0  # [deg]
    fov_up: float = 15.0  # [deg]
    points_per_second: int = Field(300_000, gt=0)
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
        return Scan(self.points[keep], self.ring[keep], self.time[keep], self.label[keep], self.actor[keep], self.actor_ids)


class Lidar:
    def __init__(self, config: LidarConfig, world: World, rng: np.random.Generator) -> None:
        self.config = config
        self.world = world
        self.rng = rng
        self.elevations = np.radians(np.linspace(config.fov_down, config.fov_up, config.channels))
        self.column_time = np.arange(config.columns) / config.columns  # [0, 1)

    def mount(self) -> np.ndarray:
        """Sensor pose in the vehicle frame (vehicle origin: box centre on the ground)."""
        pose = np.eye(4)
        pose[:3, 3] = (self.config.mount_forward, 0.0, self.config.mount_height)
        return pose

    def local_directions(self, phase: float) -> np.ndarray:
        """(columns, channels, 3) unit ray directions in the sensor frame."""
        azimuth = phase - 2.0 * np.pi * self.column_time  # clockwise from above
        ce, se = np.cos(self.elevations), np.sin(self.elevations)
        ca, sa = np.cos(azimuth)[:, None], np.sin(azimuth)[:, None]
        return np.stack([ca * ce, sa * ce, np.broadcast_to(se, (len(azimuth), len(ce)))], axis=-1)

    def column_poses(self, start: np.ndarray, end: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Rotation (columns, 3, 3) and position (columns, 3) of the sensor at each firing."""
        n = len(self.column_time)
        if not self.config.rolling_shutter:
            return np.broadcast_to(end[:3, :3], (n, 3, 3)), np.broadcast_to(end[:3, 3], (n, 3))
        # Slerp: the start rotation turned by a growing fraction of the relative rotation.
        turn = Rotation.from_matrix(start[:3, :3].T @ end[:3, :3]).as_rotvec()
        rot = start[:3, :3] @ Rotation.from_rotvec(self.column_time[:, None] * turn).as_matrix()
        pos = start[:3, 3] + self.column_time[:, None] * (end[:3, 3] - start[:3, 3])
        return rot, pos

    def scan(self, start: np.ndarray, end: np.ndarray) -> Scan:
        """One sweep fired while the sensor moves from world pose ``start`` to ``end``."""
        cfg = self.config
        phase = self.rng.uniform(0.0, 2.0 * np.pi) if cfg.random_phase else 0.0
        local = self.local_directions(phase)
        rot, pos = self.column_poses(start, end)
        directions = np.matmul(local, rot.transpose(0, 2, 1)).reshape(-1, 3)
        origins = np.repeat(pos, cfg.channels, axis=0)
        hits = self.world.cast(origins, directions, cfg.range)
        distance = hits.distance + self.rng.normal(0.0, cfg.noise_std, len(hits.distance))
        keep = np.isfinite(distance) & (distance > cfg.min_range)
        if cfg.dropout > 0:
            keep &= self.rng.random(len(distance)) >= cfg.dropout
        ring = np.tile(np.arange(cfg.channels, dtype=np.uint8), len(self.column_time))
        time = np.repeat(self.column_time, cfg.channels)
        points = local.reshape(-1, 3)[keep] * distance[keep, None]
        return Scan(points, ring[keep], time[keep], hits.label[keep], hits.actor[keep], hits.actor_ids)
