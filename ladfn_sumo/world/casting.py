"""Ray casting against the static world's one Embree BVH, built once.

Two engines wrap Embree; both are kept because the choice is made by measurement
(``tools/bench_lidar.py``): open3d's ``RaycastingScene`` (multi-threaded, returns the
hit distance) and embreex through trimesh's wrapper (single-threaded, distance from the
ray parameter). The default is the faster one on this machine: open3d.
"""

from __future__ import annotations

import os
from typing import Protocol

import numpy as np


class Caster(Protocol):
    def cast(self, origins: np.ndarray, directions: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Distance to the first hit (inf: none) and the hit triangle (-1: none) per ray;
        ``directions`` are unit vectors."""


class Open3dCaster:
    def __init__(self, vertices: np.ndarray, faces: np.ndarray, threads: int = 0) -> None:
        from ladfn_sumo.errors import held_signals

        with held_signals():  # errors.held_signals: its initialisation must not be cut
            import open3d as o3d
        self._o3d = o3d
        self._threads = threads or os.cpu_count() or 1  # explicit: open3d's own default may be capped
        self._scene = o3d.t.geometry.RaycastingScene(nthreads=threads)
        self._scene.add_triangles(
            o3d.core.Tensor(np.ascontiguousarray(vertices, dtype=np.float32)),
            o3d.core.Tensor(np.ascontiguousarray(faces, dtype=np.uint32)),
        )

    def cast(self, origins: np.ndarray, directions: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        rays = np.hstack([origins, directions]).astype(np.float32)
        out = self._scene.cast_rays(self._o3d.core.Tensor(rays), nthreads=self._threads)
        t = out["t_hit"].numpy().astype(np.float64)
        face = out["primitive_ids"].numpy().astype(np.int64)
        face[~np.isfinite(t)] = -1
        return t, face


class EmbreeCaster:
    def __init__(self, vertices: np.ndarray, faces: np.ndarray, threads: int = 0) -> None:
        from trimesh.ray.ray_pyembree import _EmbreeWrap

        # trimesh's wrapper shifts coordinates to the mesh's corner for float32 precision.
        self._scene = _EmbreeWrap(vertices, np.asarray(faces), scale=1.0)

    def cast(self, origins: np.ndarray, directions: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        out = self._scene.run(origins, directions, output=1)
        face = np.asarray(out["primID"], dtype=np.int64)
        t = np.asarray(out["tfar"], dtype=np.float64)
        miss = face < 0
        t[miss], face[miss] = np.inf, -1
        return t, face


def make_caster(engine: str, vertices: np.ndarray, faces: np.ndarray, threads: int) -> Caster:
    engines = {"open3d": Open3dCaster, "embree": EmbreeCaster}
    return engines[engine](vertices, faces, threads)
