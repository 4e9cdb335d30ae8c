"""The ``loam`` backend: the paper's estimator family, after LOAM (Zhang & Singh, RSS
2014) and A-LOAM's mapping stage: scan-to-map registration of LOAM features with
point-to-plane (planes) and point-to-line (edges) residuals and a robust kernel.

Per sweep:

1. A-LOAM features of the raw sweep (``features.py``): less-sharp edges and less-flat
   planes, one point per voxel.
2. Guess: the last pose moved by the *mean* motion of the last ``motion_window`` sweeps
   (constant velocity). With the last sweep's motion alone, each sweep's error feeds the
   next guess and the loop oscillates into divergence: measured on this simulator, ICP
   of every flavour tried (point-to-point, point-to-plane, GICP) diverged within ~40
   sweeps that way and stayed stable with the mean of 5.
3. Coarse: open3d's point-to-plane ICP (Tukey kernel, halving from a wide kernel while
   the map is young) of the deskewed features against the local map's planes.
4. Fine: robust Gauss-Newton steps (open3d's point-to-plane estimator on explicit
   correspondences) on the LOAM residuals: each plane feature to the plane of its
   nearest plane-map point, each edge feature to the line of its nearest edge-map point
   (a point-to-line distance is two point-to-plane rows), the features re-deskewed with
   the motion estimated so far before each step.
5. The deskewed features, placed with the new pose, join the local maps where these have
   no point yet. Map normals and line directions (open3d's covariance estimate of each
   map point's neighbourhood) are refreshed every ``geometry_every`` sweeps.
"""

from __future__ import annotations

import numpy as np
import open3d as o3d
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field
from scipy.spatial import cKDTree
from scipy.spatial.transform import Rotation

from ladfn_sumo.geometry import invert, transform_points
from ladfn_sumo.odometry import features
from ladfn_sumo.sensor.lidar import LidarConfig

_reg = o3d.pipelines.registration


class LoamSettings(BaseModel):
    model_config = ConfigDict(extra="forbid")

    edge_voxel: float = Field(0.3, gt=0.0)  # [m] one edge feature per voxel
    plane_voxel: float = Field(0.5, gt=0.0)  # [m] one plane feature per voxel
    map_voxel: float = Field(0.25, gt=0.0)  # [m] one map point per voxel
    map_radius: float = Field(50.0, gt=0.0)  # [m] local map kept around the sensor
    geometry_radius: float = Field(1.0, gt=0.0)  # [m] neighbourhood of a map point's plane/line
    geometry_neighbours: int = Field(20, ge=5)
    geometry_every: int = Field(5, ge=1)  # sweeps between refreshes of map normals/lines and crops
    line_dominance: float = Field(3.0, gt=1.0)  # largest / middle eigenvalue for a line
    max_correspondence: float = Field(1.0, gt=0.0)  # [m]
    loss: Literal["huber", "tukey"] = "huber"  # A-LOAM's mapping uses Huber (0.1)
    tukey_k: float = Field(0.2, gt=0.0)  # [m] kernel width (Huber: where it turns linear) ...
    tukey_k_start: float = Field(2.0, gt=0.0)  # [m] ... after halving from this, first sweeps
    icp_iterations: int = Field(30, ge=0)  # coarse point-to-plane ICP (0: none)
    refine_steps: int = Field(3, ge=0)  # fine point-to-line/plane Gauss-Newton steps
    motion_window: int = Field(5, ge=1)  # sweeps averaged into the constant-velocity guess
    deskew: bool = True


class LoamOdometry:
    def __init__(self, settings: LoamSettings, lidar: LidarConfig) -> None:
        # open3d's ICP sums residuals in parallel, and a parallel sum's order changes the
        # last bits, which a closed loop amplifies: one open3d thread keeps a seed's run
        # identical (ray casting passes its own thread count and stays parallel).
        o3d.utility.set_max_threads(1)
        self.settings = settings
        self.lidar = lidar
        self.pose = np.eye(4)
        self.motions: list[np.ndarray] = []  # twists of the last sweeps
        self.edge_map = FeatureMap(settings, lines=True)
        self.plane_map = FeatureMap(settings, lines=False)
        self.sweeps = 0

    def register(self, points: np.ndarray, times: np.ndarray, rings: np.ndarray | None = None,
                 found: features.Features | None = None) -> np.ndarray:
        """Pose of the sensor at the end of this sweep in the odometry frame (first = I).

        ``rings`` (the beam of each point) lets the features follow each scan line; without
        it they are recovered from the elevation angles. ``found``: this sweep's features
        if the caller already extracted them."""
        if found is None:
            found = features.extract(points, beam_index(points, self.lidar) if rings is None else rings)
        edges = Cloud.pick(points, times, found.less_sharp, self.settings.edge_voxel)
        planes = Cloud.pick(points, times, found.less_flat, self.settings.plane_voxel)
        previous = self.pose
        if self.sweeps > 0 and self.plane_map.ready:
            self.pose = self._align(edges, planes, previous)
            self.motions = (self.motions + [twist(invert(previous) @ self.pose)])[-self.settings.motion_window:]
        motion = invert(previous) @ self.pose
        refresh = self.sweeps % self.settings.geometry_every == 0
        for layer, cloud in ((self.edge_map, edges), (self.plane_map, planes)):
            layer.add(transform_points(self.pose, cloud.at_end(motion, self.settings.deskew)))
            if refresh or not layer.ready:
                layer.crop(self.pose[:3, 3], self.settings.map_radius)
                layer.refresh()
        self.sweeps += 1
        return self.pose.copy()

    def _align(self, edges: "Cloud", planes: "Cloud", previous: np.ndarray) -> np.ndarray:
        s = self.settings
        pose = previous @ (untwist(np.mean(self.motions, axis=0)) if self.motions else np.eye(4))
        source = np.vstack([edges.at_end(invert(previous) @ pose, s.deskew), planes.at_end(invert(previous) @ pose, s.deskew)])
        cloud = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(source))
        kernels = [s.tukey_k_start / 2**i for i in range(8) if s.tukey_k_start / 2**i > s.tukey_k] if self.sweeps < 3 else []
        for kernel in (kernels + [s.tukey_k]) if s.icp_iterations else []:
            result = _reg.registration_icp(
                cloud, self.plane_map.cloud, max(s.max_correspondence, kernel), pose,
                _reg.TransformationEstimationPointToPlane(_loss(s.loss, kernel)),
                _reg.ICPConvergenceCriteria(max_iteration=s.icp_iterations))
            pose = result.transformation
        for _ in range(s.refine_steps):
            motion = invert(previous) @ pose
            rows = [self.edge_map.rows(transform_points(pose, edges.at_end(motion, s.deskew)), s.max_correspondence),
                    self.plane_map.rows(transform_points(pose, planes.at_end(motion, s.deskew)), s.max_correspondence)]
            src, foot, normal = (np.vstack(column) for column in zip(*rows))
            if len(src) < 10:
                break
            step = _robust_step(src, foot, normal, pose[:3, 3], _loss(s.loss, s.tukey_k))
            if not np.isfinite(step).all():
                break
            pose = step @ pose
        return pose


def _loss(name: str, k: float):
    return _reg.HuberLoss(k=k) if name == "huber" else _reg.TukeyLoss(k=k)


def _robust_step(src: np.ndarray, foot: np.ndarray, normal: np.ndarray, about: np.ndarray, loss) -> np.ndarray:
    """One robust Gauss-Newton step on sum rho(n . (T p - q)) by open3d, about ``about``
    so that rotation and translation stay decoupled however far the ego has driven."""
    source = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(src - about))
    target = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(foot - about))
    target.normals = o3d.utility.Vector3dVector(normal)
    index = np.arange(len(src), dtype=np.int32)
    pairs = o3d.utility.Vector2iVector(np.column_stack([index, index]))
    estimator = _reg.TransformationEstimationPointToPlane(loss)
    local = estimator.compute_transformation(source, target, pairs)
    shift = np.eye(4)
    shift[:3, 3] = about
    return shift @ local @ invert(shift)


class FeatureMap:
    """A local map of feature points, at most one per voxel (what is mapped stays put),
    each with the plane normal or the line direction of its neighbourhood."""

    def __init__(self, settings: LoamSettings, lines: bool) -> None:
        self.settings = settings
        self.lines = lines
        self.points = np.zeros((0, 3))
        self._keys = np.zeros(0, dtype=np.int64)  # sorted voxel keys of the map points
        self.cloud = o3d.geometry.PointCloud()  # with geometry, as of the last refresh
        self.axis = np.zeros((0, 3))  # normal or line direction of each cloud point
        self.valid = np.zeros(0, dtype=bool)
        self._tree: cKDTree | None = None

    @property
    def ready(self) -> bool:
        return len(self.cloud.points) >= 10

    def add(self, points: np.ndarray) -> None:
        if not len(points):
            return
        keys = voxel_keys(points, self.settings.map_voxel)
        keys, first = np.unique(keys, return_index=True)
        fresh = ~np.isin(keys, self._keys, assume_unique=True)
        self._keys = np.union1d(self._keys, keys[fresh])
        self.points = np.vstack([self.points, points[first[fresh]]])

    def crop(self, centre: np.ndarray, radius: float) -> None:
        keep = np.linalg.norm(self.points - centre, axis=1) < radius
        if not keep.all():
            self.points = self.points[keep]
            self._keys = np.unique(voxel_keys(self.points, self.settings.map_voxel))

    def refresh(self) -> None:
        """Fit each map point's plane (normal) or line (direction) from its neighbours."""
        s = self.settings
        cloud = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(self.points))
        if len(self.points) < 5:
            return
        cloud.estimate_covariances(o3d.geometry.KDTreeSearchParamHybrid(s.geometry_radius, s.geometry_neighbours))
        values, vectors = np.linalg.eigh(np.asarray(cloud.covariances))
        if self.lines:
            self.axis = vectors[:, :, 2]
            self.valid = values[:, 2] > s.line_dominance * values[:, 1]
        else:
            self.axis = vectors[:, :, 0]
            self.valid = values[:, 1] > 0.05 * values[:, 2]  # a plane, not a line of ring points
        cloud.normals = o3d.utility.Vector3dVector(self.axis)
        self.cloud = cloud.select_by_index(np.flatnonzero(self.valid)) if not self.lines else cloud
        self._cloud_points = np.asarray(cloud.points)
        self._tree = cKDTree(self._cloud_points)

    def rows(self, query: np.ndarray, reach: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Point-to-plane rows (point, foot, unit normal) pairing ``query`` with the map."""
        if self._tree is None or not len(query):
            return (np.zeros((0, 3)),) * 3
        distance, index = self._tree.query(query, distance_upper_bound=reach)
        hit = np.flatnonzero(np.isfinite(distance))
        hit = hit[self.valid[index[hit]]]
        p, q, a = query[hit], self._cloud_points[index[hit]], self.axis[index[hit]]
        if not self.lines:
            return p, q, a
        # Distance to the line (q, a) = residuals along two normals perpendicular to it.
        n1 = np.cross(a, p - q)
        length = np.linalg.norm(n1, axis=1)
        ok = length > 1e-9
        p, q, a, n1 = p[ok], q[ok], a[ok], n1[ok] / length[ok, None]
        return np.vstack([p, p]), np.vstack([q, q]), np.vstack([n1, np.cross(a, n1)])


class Cloud:
    """Raw feature points with their firing times."""

    def __init__(self, points: np.ndarray, times: np.ndarray) -> None:
        self.points, self.times = points, times

    @classmethod
    def pick(cls, points: np.ndarray, times: np.ndarray, index: np.ndarray, size: float) -> "Cloud":
        """One point per voxel of ``size`` among ``points[index]``."""
        chosen = index[voxel_pick(points[index], size)]
        return cls(points[chosen], times[chosen])

    def __len__(self) -> int:
        return len(self.points)

    def at_end(self, motion: np.ndarray, enabled: bool = True) -> np.ndarray:
        return deskew(self.points, self.times, motion) if enabled else self.points


def twist(pose: np.ndarray) -> np.ndarray:
    """(tx, ty, tz, rx, ry, rz) of a rigid transform: translation and rotation vector."""
    return np.r_[pose[:3, 3], Rotation.from_matrix(pose[:3, :3]).as_rotvec()]


def untwist(vector: np.ndarray) -> np.ndarray:
    pose = np.eye(4)
    pose[:3, :3] = Rotation.from_rotvec(vector[3:]).as_matrix()
    pose[:3, 3] = vector[:3]
    return pose


def deskew(points: np.ndarray, times: np.ndarray, motion: np.ndarray) -> np.ndarray:
    """Points moved to the sweep's last instant, for a sensor that moved by ``motion``
    over the sweep (translation linear, rotation slerped, as the LIDAR model fires):
    p_end = R^T (R(t w) p + (t - 1) t_m)."""
    rotvec = Rotation.from_matrix(motion[:3, :3]).as_rotvec()
    rot = Rotation.from_rotvec(times[:, None] * rotvec).as_matrix()
    moved = np.einsum("nij,nj->ni", rot, points) + (times - 1.0)[:, None] * motion[:3, 3]
    return moved @ motion[:3, :3]


def voxel_keys(points: np.ndarray, size: float) -> np.ndarray:
    """One int64 per voxel: 21 bits per axis, enough for +-10^6 voxels each way."""
    cell = np.floor(points / size).astype(np.int64) + (1 << 20)
    return (cell[:, 0] << 42) | (cell[:, 1] << 21) | cell[:, 2]


def voxel_pick(points: np.ndarray, size: float) -> np.ndarray:
    """Indices of the first point in each occupied voxel."""
    if len(points) == 0:
        return np.zeros(0, dtype=np.int64)
    _, first = np.unique(voxel_keys(points, size), return_index=True)
    return np.sort(first)


def beam_index(points: np.ndarray, lidar: LidarConfig) -> np.ndarray:
    """Ring of each point from its elevation, for callers without ring indices."""
    elevation = np.degrees(np.arctan2(points[:, 2], np.hypot(points[:, 0], points[:, 1])))
    spacing = (lidar.fov_up - lidar.fov_down) / max(lidar.channels - 1, 1)
    return np.clip(np.rint((elevation - lidar.fov_down) / spacing), 0, lidar.channels - 1).astype(np.uint8)
