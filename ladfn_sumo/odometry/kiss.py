"""The ``kiss`` backend: the KISS-ICP library (Vizzo et al., RA-L 2023), point-to-point
ICP against a voxel-hash local map with adaptive threshold and constant-velocity
deskewing, configured for a sparse 16-beam sensor.

KISS-ICP downsamples a sweep twice: once (half a voxel) for its map, and that again (one
and a half voxels) for the points it registers — made for 64-beam sensors. For sparse ones
(16 and 32 beams, Livox) its maintainers register the once-downsampled frame instead
(kiss-icp issues #128, #239, #240: "remove the second downsample"); ``sparse`` does that (off by
default: on these sweeps it drifts more, docs/odometry.md), the library otherwise as it is."""

from __future__ import annotations

import numpy as np
from kiss_icp.config import KISSConfig
from kiss_icp.kiss_icp import KissICP
from kiss_icp.voxelization import voxel_down_sample
from pydantic import BaseModel, ConfigDict, Field


class KissSettings(BaseModel):
    model_config = ConfigDict(extra="forbid")

    voxel_size: float = Field(0.5, gt=0.0)  # [m] KISS-ICP default is range / 100
    max_points_per_voxel: int = Field(20, ge=1)  # KISS-ICP's map: points kept per voxel
    deskew: bool = True  # undistort each sweep with the per-point times
    initial_threshold: float = Field(2.0, gt=0.0)  # [m]
    min_motion_th: float = Field(0.1, ge=0.0)  # [m]
    max_num_iterations: int = Field(500, ge=1)  # ICP iterations at most, a sweep
    convergence_criterion: float = Field(1e-4, gt=0.0)  # ICP stops when the correction is this small
    max_num_threads: int = Field(1, ge=0)  # 1: deterministic (a parallel sum's order varies); 0: all cores
    # register the once-downsampled frame, as KISS-ICP's maintainers advise for 16/32-beam sensors (#128, #240);
    # false: the library's double downsample, made for 64 beams — and here the better (less xy drift on every
    # calibration stretch, a quarter of the time: docs/odometry.md, tools/reference/calibration_kiss)
    sparse: bool = False


def kiss_config(settings: KissSettings, max_range: float, min_range: float) -> KISSConfig:
    """KISS-ICP's own configuration for these settings (what ``kiss_icp_pipeline --config`` reads)."""
    config = KISSConfig()
    config.data.max_range = max_range
    config.data.min_range = min_range
    config.data.deskew = settings.deskew
    config.mapping.voxel_size = settings.voxel_size
    config.mapping.max_points_per_voxel = settings.max_points_per_voxel
    config.adaptive_threshold.initial_threshold = settings.initial_threshold
    config.adaptive_threshold.min_motion_th = settings.min_motion_th
    config.registration.max_num_iterations = settings.max_num_iterations
    config.registration.convergence_criterion = settings.convergence_criterion
    config.registration.max_num_threads = settings.max_num_threads
    return config


class SparseKissICP(KissICP):
    """KISS-ICP registering the frame it maps (one downsample), not a sparser copy of it."""

    def voxelize(self, iframe):
        frame_downsample = voxel_down_sample(iframe, self.config.mapping.voxel_size * 0.5)
        return frame_downsample, frame_downsample


class KissOdometry:
    def __init__(self, settings: KissSettings, max_range: float, min_range: float) -> None:
        self._kiss = (SparseKissICP if settings.sparse else KissICP)(kiss_config(settings, max_range, min_range))

    def register(self, points: np.ndarray, times: np.ndarray, rings: np.ndarray | None = None, found=None,
                 imu=None, wheels=None) -> np.ndarray:
        """Pose of the sensor at the end of this sweep in the odometry frame (first = I):
        KISS-ICP deskews every point to the sweep's last instant. ``rings`` and
        ``found`` (LOAM features) are not used, nor ``imu`` and ``wheels``: KISS-ICP's ``register_frame``
        takes no guess (it forms its own from its last motion), so it stays LIDAR-only."""
        self._kiss.register_frame(np.asarray(points, dtype=np.float64), np.asarray(times, dtype=np.float64))
        return self._kiss.last_pose.copy()
