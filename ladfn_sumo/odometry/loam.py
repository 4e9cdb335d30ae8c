"""The ``loam`` backend: the paper's estimator family, after LOAM (Zhang & Singh, RSS
2014) and A-LOAM's mapping stage, with LeGO-LOAM's ground segmentation (Shan & Englot,
IROS 2018): scan-to-map registration of LOAM features, point-to-plane (planes) and
point-to-line (edges) residuals, Tukey's robust kernel, in compiled code.

Per sweep:

1. A-LOAM features of the raw sweep (``features.py``): less-sharp edges and less-flat
   planes, one point per voxel. LeGO-LOAM's column test marks the ground; ground points
   are planes only, never edges, and form a layer of their own.
2. Guess: the last pose moved by the *mean* motion of the last ``motion_window`` sweeps
   (constant velocity). With the last sweep's motion alone, each sweep's error feeds the
   next guess and the loop oscillates into divergence: measured on this simulator, ICP
   of every flavour tried (point-to-point, point-to-plane, GICP) diverged within ~40
   sweeps that way and stayed stable with the mean of 5. The mean of 5 lags a turn's
   onset (a lane change over 15 m: 0.61 % of distance against 0.08 % with 3; docs/odometry.md,
   Calibration (g)), so the default is the mean of the last 3.
3. Registration (``registration.py``): the features deskewed with the guess's motion and
   aligned as a rigid cloud, then deskewed with that estimate and aligned again
   (``deskew: rounds``). Each alignment alternates pairing — each plane feature
   with the nearest plane point of its layer's map, each edge feature with the nearest
   edge point (its line: two point-to-plane rows) — and Gauss-Newton steps on those
   pairs. Ground rows move only z, roll and pitch (``ground_vertical``).
   With the car's IMU and wheel speeds (``imu: graph``, ``fusion.py``) the guess and the
   deskew's rotation come from the factor graph's prediction, which is also the
   registration's prior; the registration's normal equations join the graph as a factor,
   so a direction no row pins keeps the prediction's word (no floor, no threshold).
4. The deskewed features, placed with the new pose, join their maps where these have no
   point yet (``voxel_map.py``). A map point's plane normal or line direction is fitted
   when a feature is first paired with it and refitted once it is ``geometry_every``
   sweeps old: no sweep refits the whole map.

Why the ground is handled apart (measured, docs/odometry.md): A-LOAM picks edges among
ground points too, and the ground's rings move with the sensor. Paired with the rings
already mapped, they pin x, y and yaw to the last pose — the "standstill" pull that made
the previous backend lose motion while starting from rest (0.2-0.9 m at the end of the
2 s start) and that dominates in feature-poor stretches.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, field_validator
from scipy.spatial.transform import Rotation

from ladfn_sumo.geometry import invert, voxel_pick
from ladfn_sumo.odometry import features
from ladfn_sumo.odometry.fusion import Fusion, GraphSettings
from ladfn_sumo.odometry.registration import (
    ALL,
    TILT_HELD,
    VERTICAL,
    deskew_to_world,
    information,
    line_rows,
    plane_rows,
    solve_pairs_with_prior,
)
from ladfn_sumo.odometry.voxel_map import VoxelMap, use_threads
from ladfn_sumo.sensor.imu import ImuSamples
from ladfn_sumo.sensor.lidar import LidarConfig
from ladfn_sumo.sensor.wheels import WheelSpeeds

LAYERS = ("edges", "surfaces", "ground")  # edge features; plane features off and on the ground
FEATURE_RANGE = 20.0  # [m] a typical feature's distance, for how far a rotation moves it


class LoamSettings(BaseModel):
    model_config = ConfigDict(extra="forbid")

    edge_voxel: float = Field(0.3, gt=0.0)  # [m] one edge feature per voxel
    plane_voxel: float = Field(0.5, gt=0.0)  # [m] one plane feature per voxel
    ground_voxel: float = Field(0.5, gt=0.0)  # [m] one ground feature per voxel
    map_voxel: float = Field(0.25, gt=0.0)  # [m] one map point per voxel
    map_radius: float = Field(50.0, gt=0.0)  # [m] local map kept around the sensor
    geometry_radius: float = Field(1.0, gt=0.0)  # [m] neighbourhood of a map point's plane/line (<= 4 map voxels)
    geometry_neighbours: int = Field(20, ge=5)  # map points a normal or line direction is fitted to
    geometry_every: int = Field(5, ge=1)  # [sweeps] age at which a map point's plane/line is refitted
    line_dominance: float = Field(3.0, gt=1.0)  # largest / middle eigenvalue for a line
    plane_spread: float = Field(0.05, gt=0.0, lt=1.0)  # middle / largest eigenvalue for a plane (not a ring's line)
    ground_spread: float = Field(0.2, gt=0.0, lt=1.0)  # the same on the ground; narrower: a level line's normal
    max_correspondence: float = Field(1.0, gt=0.0)  # [m]
    kernel: float = Field(0.2, gt=0.0)  # [m] Tukey's width ...
    kernel_start: float = Field(2.0, gt=0.0)  # [m] ... after halving from this, first sweeps and retries
    retry_inliers: float = Field(0.9, ge=0.0, le=1.0)  # fewer rows within the kernel: align again, from wide
    pairings: int = Field(6, ge=1)  # pairing rounds per deskew round, each followed by ...
    steps: int = Field(4, ge=1)  # ... Gauss-Newton steps on those pairs
    converged: float = Field(1e-4, gt=0.0)  # [m, rad] a step this small ends the steps on one set of pairs
    # [m] a pose change (or a new deskew) that moves the features less keeps the pairs
    repair: float = Field(0.01, gt=0.0)
    motion_window: int = Field(3, ge=1)  # sweeps averaged into the constant-velocity guess
    ground_vertical: bool = True  # LeGO-LOAM: ground rows move only z, roll and pitch
    # "rounds": deskewed with the guess, aligned as a rigid cloud, deskewed again with that
    # estimate and aligned again; "off": the points come deskewed
    deskew: Literal["rounds", "off"] = "rounds"
    deskew_rounds: int = Field(3, ge=1)  # at most (fewer when deskewing again moves no feature by ``repair``)
    # the car's IMU: "graph" (the default) the pose fused with the preintegrated IMU and the wheel speeds in one
    # factor graph (odometry/fusion.py); "off" the paper's LIDAR-only LOAM. Without IMU samples: off
    imu: Literal["off", "graph"] = "graph"
    graph: GraphSettings = GraphSettings()  # "graph"'s noise figures

    @field_validator("imu", mode="before")
    @classmethod
    def _yaml_off(cls, value):  # YAML reads a bare `off` as false
        return "off" if value is False else value


class LoamOdometry:
    def __init__(self, settings: LoamSettings, lidar: LidarConfig, threads: int = 0) -> None:
        use_threads(threads)
        s = self.settings = settings
        self.lidar = lidar
        self.pose = np.eye(4)
        self.motions: list[np.ndarray] = []  # twists of the last sweeps
        shape = {"edges": s.line_dominance, "surfaces": s.plane_spread, "ground": s.ground_spread}
        self.maps = {name: VoxelMap(s.map_voxel, s.geometry_radius, s.geometry_neighbours, name == "edges",
                                    shape[name], s.geometry_every, ground=name == "ground") for name in LAYERS}
        self.sweeps = 0
        self.counts = {"deskew rounds": 0, "pairings": 0, "retries": 0}  # over the run (bench_loop)
        self.fusion = Fusion(s.graph) if s.imu == "graph" else None
        self._guess: np.ndarray | None = None  # this sweep's end pose as the graph predicts it (None: no graph)
        self.covariance: np.ndarray | None = None  # 6x6 of the last pose ("graph": rotation, translation, world axes)
        # [m^2] a row's residual variance times the graph's inflation, the last sweep's: the rows' units
        self._row_scale = s.graph.lidar_noise_floor**2 * s.graph.lidar_inflation
        self._turn: np.ndarray | None = None  # this sweep's rotation vector, the graph's prediction's (None: none)
        self._settled: dict | None = None  # the last pairs, when the registration's last step left them valid
        below = np.linspace(lidar.fov_down, lidar.fov_up, lidar.channels) < 0.0
        self.ground_rings = max(int(below.sum()) - 1, 0)  # pairs of beams below the horizon

    def register(self, points: np.ndarray, times: np.ndarray, rings: np.ndarray | None = None,
                 found: features.Features | None = None, imu: ImuSamples | None = None,
                 wheels: WheelSpeeds | None = None) -> np.ndarray:
        """Pose of the sensor at the end of this sweep in the odometry frame (first = I).

        ``rings`` (the beam of each point) lets the features follow each scan line; without
        it they are recovered from the elevation angles. ``found``: this sweep's features
        if the caller already extracted them. ``imu``: the inertial samples since the last
        sweep and ``wheels`` the wheel-speed reports (used with ``imu: graph``)."""
        s = self.settings
        self._turn, self._guess = None, None
        fused = self.fusion is not None and imu is not None and len(imu.time)
        if fused and self.fusion.started:
            self._guess = self.fusion.predict(imu)
            self._turn = twist(invert(self.pose) @ self._guess)[3:]
        rings = beam_index(points, self.lidar) if rings is None else rings
        found = features.extract(points, rings) if found is None else found
        ground = features.ground_mask(points, rings, self.lidar.columns, self.ground_rings)
        clouds = {
            "edges": Cloud.pick(points, times, found.less_sharp[~ground[found.less_sharp]], s.edge_voxel),
            "surfaces": Cloud.pick(points, times, found.less_flat[~ground[found.less_flat]], s.plane_voxel),
            "ground": Cloud.pick(points, times, found.less_flat[ground[found.less_flat]], s.ground_voxel),
        }
        previous, begin = self.pose, self.pose
        if self.sweeps > 0 and sum(len(layer) for layer in self.maps.values()) >= 10:
            begin, self.pose = self._align(clouds, previous)
            if self._guess is not None:
                self.pose = self.fusion.update(self.pose, *self._information(clouds, begin, self.pose), wheels)
                self.covariance = self.fusion.covariance()
            self.motions = (self.motions + [twist(invert(previous) @ self.pose)])[-s.motion_window:]
        elif self._guess is not None:  # nothing to register against: the graph's word alone
            self.pose = self.fusion.update(None, None, None, wheels)
            self.covariance = self.fusion.covariance()
        elif self.sweeps == 0 and fused:
            self.fusion.start(imu, wheels)
        motion = self._motion(begin, self.pose)
        for name, layer in self.maps.items():
            layer.add(clouds[name].placed(motion, self.pose))
            layer.crop(self.pose[:3, 3], s.map_radius)
        self.sweeps += 1
        return self.pose.copy()

    def _align(self, clouds: dict[str, "Cloud"], previous: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The registration of step 3: the sweep's first and last poses, from the last
        sweep's end and the guess (the graph's prediction; without it, constant velocity).
        While the map is young, and again when fewer than ``retry_inliers`` of the rows end
        within the kernel (a manoeuvre the guess did not foresee), the kernel starts wide and
        halves down to ``kernel``."""
        s = self.settings
        motion = np.mean(self.motions, axis=0) if self.motions else np.zeros(6)
        guess = previous @ untwist(motion)  # constant velocity
        if self._guess is not None:
            guess = self._guess  # the graph's prediction: the last state moved by the preintegrated IMU
        # the graph's prediction as the registration's prior (its information over the motion since the last
        # state); none without the graph
        prior = self._prior() if self._guess is not None and s.graph.prior else np.zeros((6, 6))
        wide = [s.kernel_start / 2**i for i in range(8) if s.kernel_start / 2**i > s.kernel] + [s.kernel]
        begin, end, inliers = self._align_from(clouds, previous, guess, prior, wide if self.sweeps < 3 else [s.kernel])
        if inliers < s.retry_inliers and self.sweeps >= 3:
            self.counts["retries"] += 1
            begin, end, _ = self._align_from(clouds, previous, guess, prior, wide)
        return begin, end

    def _align_from(self, clouds, previous, guess, prior, kernels):
        """Align from ``guess`` with each kernel in turn, ``prior`` the information of a prior
        at the guess (``solve_pairs_with_prior``); the fraction of rows within the last kernel
        at the last pairing comes with the poses."""
        s = self.settings
        begin, end, inliers = previous, guess, 1.0
        group = self._groups()
        deskewed, ids = None, None
        for round_ in range(s.deskew_rounds if s.deskew == "rounds" else 1):
            motion = self._motion(begin, end)  # this round's
            if deskewed is not None and _moves(motion - deskewed) < s.repair:
                break  # deskewing again would move no feature by more than ``repair``
            deskewed = motion
            self.counts["deskew rounds"] += 1
            for kernel in kernels if round_ == 0 else kernels[-1:]:
                for attempt in range(s.pairings):
                    self.counts["pairings"] += 1
                    # A new deskew moves the features by millimetres: the last pairs hold.
                    src, foot, normal, groups, ids = self._pairs(clouds, motion, end, max(s.max_correspondence, kernel),
                                                                 group, ids if attempt == 0 else None)
                    inliers = (float(np.mean(np.abs(np.einsum("ij,ij->i", normal, src - foot)) < kernel))
                               if len(src) else 0.0)
                    new_begin, new_end = solve_pairs_with_prior(src, foot, normal, groups, begin, end, kernel, s.steps,
                                                                s.converged, prior, guess)
                    change = invert(end) @ new_end
                    begin, end = new_begin, new_end
                    self._settled = ids if _moves(twist(change)) < s.repair else None
                    if self._settled is not None:
                        break  # the pose barely moved: the pairs would not change
        return begin, end, inliers

    @property
    def graph_seconds(self) -> float | None:
        """[s] the fused graph's time over the run (``graph``), or None: no graph."""
        return self.fusion.seconds if self.fusion is not None else None

    def increment_covariance(self) -> np.ndarray | None:
        """6x6 covariance of the last sweep's motion in its own axes (``graph``: the fused
        graph's, ``Fusion.increment_covariance``), or None (no graph, or no motion yet)."""
        return self.fusion.increment_covariance() if self.fusion is not None and self.fusion.k >= 1 else None

    def _groups(self) -> dict[str, int]:
        """The degrees of freedom each layer's rows move (LeGO-LOAM's ground: z, roll, pitch);
        where the graph's IMU holds roll and pitch (``graph.lidar_tilt`` off), yaw and
        translation (the ground: z)."""
        s = self.settings
        group = {name: VERTICAL if name == "ground" and s.ground_vertical else ALL for name in LAYERS}
        if self._guess is not None and not s.graph.lidar_tilt:
            group = {name: TILT_HELD[g] for name, g in group.items()}
        return group

    def _prior(self) -> np.ndarray:
        """The graph's prediction's information over the degrees of freedom the rows may move
        (yaw and translation where the graph's IMU holds the tilt, ``graph.lidar_tilt`` off;
        else all six), as the registration's coordinates and in its rows' units: times the
        rows' residual variance and inflation (the last sweep's), which the rows' own normal
        equations leave out."""
        g = self.settings.graph
        free = np.arange(6) if g.lidar_tilt else np.arange(2, 6)
        covariance = self.fusion.prediction_covariance()
        out = np.zeros((6, 6))
        out[np.ix_(free, free)] = np.linalg.inv(covariance[np.ix_(free, free)]) * self._row_scale
        return out

    def _information(self, clouds: dict[str, "Cloud"], begin: np.ndarray,
                     end: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The registration's cost about its end pose, linearised: its information (6x6) and
        gradient (6), rotation and translation about the sensor, world axes — the rows paired
        anew at the solution, J^T W J and J^T W r at the final kernel, each layer's over its
        own weighted residuals' variance (at least the graph's floor) and all over the graph's
        inflation. A layer's residuals are its own kind (a point's distance to a line, to a
        facade, to the ground) with their own spread — on the rich stretch (a) the edges'
        about 4 cm, the facets' 3.4, the ground's 2 — and a layer of fewer than 10 weighted
        rows gives none, as the rows as a whole gave none below 10: too few to say how far
        they may be trusted. On a bare road the curbs give a handful a sweep ((j): a median
        of 6 facets and 4 edges beside 1800 ground rows), which under the ground's pooled
        variance counted as sure as the ground and pulled the pose along the road
        (the fused loam on (j), seed 0: the sweeps' motion inside its 95 % bound 53 % of the
        time, 90 % with each layer's own; through the bare bend (k) the same few rows' word on
        the heading is lost too). With the graph's prior in the registration the
        gradient is what the prior held against the rows; without, about zero."""
        s = self.settings
        motion = self._motion(begin, end)
        layers, _ = self._layer_rows(clouds, motion, end, max(s.max_correspondence, s.kernel), self._groups(),
                                     self._settled)
        matrix, gradient, pooled = layered_information(layers, end[:3, 3].copy(), s.kernel, s.graph.lidar_noise_floor)
        if pooled is None:
            return np.zeros((6, 6)), np.zeros(6)
        self._row_scale = pooled * s.graph.lidar_inflation  # the registration weighs every row alike: its prior's units
        return matrix / s.graph.lidar_inflation, gradient / s.graph.lidar_inflation

    def _motion(self, begin: np.ndarray, end: np.ndarray) -> np.ndarray:
        """The sweep's motion from ``begin`` to ``end`` (a twist) as the deskew takes it: its
        rotation the graph's prediction's when there is one; zeros with ``deskew: off``."""
        if self.settings.deskew == "off":
            return np.zeros(6)
        motion = twist(invert(begin) @ end)
        return motion if self._turn is None else np.r_[motion[:3], self._turn]

    def _pairs(self, clouds, motion, pose, reach, group, ids=None):
        """Rows (point, foot, normal, group) of every feature paired with its layer's map,
        and the pairs (map point ids per layer); ``ids``: pairs to keep."""
        layers, paired = self._layer_rows(clouds, motion, pose, reach, group, ids)
        return *(np.concatenate(column) for column in zip(*layers)), paired

    def _layer_rows(self, clouds, motion, pose, reach, group, ids=None):
        """``_pairs``' rows a layer at a time (a list of (point, foot, normal, group)), and the pairs."""
        rows, paired = [], {}
        for name, layer in self.maps.items():
            world = clouds[name].placed(motion, pose)
            paired[name] = layer.pair(world, reach, self.sweeps) if ids is None else ids[name]
            make = line_rows if layer.lines else plane_rows
            src, foot, normal = make(world, paired[name], layer.flat_points(), layer.flat_axis())
            rows.append((src, foot, normal, np.full(len(src), group[name], dtype=np.int64)))
        return rows, paired


def layered_information(layers, centre: np.ndarray, kernel: float,
                        floor: float) -> tuple[np.ndarray, np.ndarray, float | None]:
    """The rows' information (6x6) and gradient (6) about the pose they were placed with
    (``registration.information``: rotation about ``centre``, translation), each layer's
    rows (a list of (point, foot, normal, group)) over that layer's own weighted residual
    variance, at least ``floor`` squared; a layer with fewer than 10 weighted rows gives
    nothing (no variance to speak of). Also the pooled variance of all rows [m^2] (None:
    fewer than 10 in all)."""
    matrix, gradient = np.zeros((6, 6)), np.zeros(6)
    squares_all, weights_all, rows_all = 0.0, 0.0, 0
    for src, foot, normal, groups in layers:
        if len(src) < 10:
            continue
        part, pull, squares, weights, rows = information(src, foot, normal, groups, centre, kernel)
        if rows < 10:
            continue
        variance = max(squares / max(weights - 1.0, 1.0), floor**2)
        matrix, gradient = matrix + part / variance, gradient + pull / variance
        squares_all, weights_all, rows_all = squares_all + squares, weights_all + weights, rows_all + rows
    if rows_all < 10:
        return matrix, gradient, None
    return matrix, gradient, max(squares_all / max(weights_all - 6.0, 1.0), floor**2)


def _moves(change: np.ndarray) -> float:
    """[m] about how far a twist moves the features: its translation plus its rotation
    over ``FEATURE_RANGE``."""
    return float(np.linalg.norm(change[:3]) + FEATURE_RANGE * np.linalg.norm(change[3:]))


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

    def placed(self, motion: np.ndarray, pose: np.ndarray) -> np.ndarray:
        """The points moved to the sweep's end (``motion``: the sweep's twist) and placed
        with ``pose``."""
        return deskew_to_world(self.points, self.times, motion[3:], motion[:3], pose)


def twist(pose: np.ndarray) -> np.ndarray:
    """(tx, ty, tz, rx, ry, rz) of a rigid transform: translation and rotation vector."""
    return np.r_[pose[:3, 3], Rotation.from_matrix(pose[:3, :3]).as_rotvec()]


def untwist(vector: np.ndarray) -> np.ndarray:
    pose = np.eye(4)
    pose[:3, :3] = Rotation.from_rotvec(vector[3:]).as_matrix()
    pose[:3, 3] = vector[:3]
    return pose


def beam_index(points: np.ndarray, lidar: LidarConfig) -> np.ndarray:
    """Ring of each point from its elevation, for callers without ring indices."""
    elevation = np.degrees(np.arctan2(points[:, 2], np.hypot(points[:, 0], points[:, 1])))
    spacing = (lidar.fov_up - lidar.fov_down) / max(lidar.channels - 1, 1)
    return np.clip(np.rint((elevation - lidar.fov_down) / spacing), 0, lidar.channels - 1).astype(np.uint8)
