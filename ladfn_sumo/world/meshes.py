"""Mesh primitives of the static world, each built with trimesh.

Sizes are drawn from ranges typical of European streets; every random draw takes an
explicit ``numpy.random.Generator`` so a world is a pure function of its seed.
"""

from __future__ import annotations

import math

import numpy as np
import shapely
import trimesh
from shapely.geometry import Polygon


def box(centre: tuple[float, float, float], size: tuple[float, float, float], yaw: float = 0.0) -> trimesh.Trimesh:
    transform = trimesh.transformations.rotation_matrix(yaw, (0, 0, 1))
    transform[:3, 3] = centre
    return trimesh.creation.box(extents=size, transform=transform)


def tree(x: float, y: float, ground: float, rng: np.random.Generator) -> trimesh.Trimesh:
    """A trunk and an irregular crown: an icosphere whose vertices are pushed in and out
    radially, stretched into an ellipsoid, so no two trees present the same facets."""
    trunk_h = rng.uniform(1.8, 3.5)  # [m]
    trunk_r = rng.uniform(0.12, 0.3)  # [m]
    trunk = trimesh.creation.cylinder(radius=trunk_r, height=trunk_h, sections=8)
    trunk.apply_translation((x, y, ground + 0.5 * trunk_h))
    crown = trimesh.creation.icosphere(subdivisions=2, radius=1.0)
    radius = rng.uniform(1.4, 3.2)
    stretch = np.array([1.0, rng.uniform(0.8, 1.2), rng.uniform(0.9, 1.5)])
    bumps = rng.uniform(0.75, 1.2, size=len(crown.vertices))[:, None]
    crown.vertices = crown.vertices * bumps * stretch * radius
    crown.apply_translation((x, y, ground + trunk_h + 0.8 * radius * stretch[2]))
    return trimesh.util.concatenate([trunk, crown])


def pole(x: float, y: float, ground: float, towards: float, rng: np.random.Generator) -> trimesh.Trimesh:
    """A street lamp: a mast with an arm reaching ``towards`` (yaw [rad]) and a head."""
    height = rng.uniform(6.0, 8.5)
    mast = trimesh.creation.cylinder(radius=0.09, height=height, sections=8)
    mast.apply_translation((x, y, ground + 0.5 * height))
    arm_len = rng.uniform(1.2, 2.0)
    c, s = math.cos(towards), math.sin(towards)
    arm = box((x + 0.5 * arm_len * c, y + 0.5 * arm_len * s, ground + height - 0.1), (arm_len, 0.08, 0.08), towards)
    head = box((x + arm_len * c, y + arm_len * s, ground + height - 0.25), (0.6, 0.3, 0.2), towards)
    return trimesh.util.concatenate([mast, arm, head])


def building(footprint: Polygon, height: float, ground: float, rib_spacing: float) -> trimesh.Trimesh:
    """The footprint extruded to ``height``, with shallow vertical ribs (pilasters,
    window frames) along the facades every ``rib_spacing`` metres (0: plain walls)."""
    footprint = shapely.geometry.polygon.orient(footprint, sign=1.0)
    body = trimesh.creation.extrude_polygon(footprint, height)
    parts = [body]
    if rib_spacing > 0:
        parts += _ribs(np.asarray(footprint.exterior.coords), height, rib_spacing)
    mesh = trimesh.util.concatenate(parts)
    mesh.apply_translation((0, 0, ground))
    return mesh


def _ribs(ring: np.ndarray, height: float, spacing: float) -> list[trimesh.Trimesh]:
    ribs = []
    for a, b in zip(ring[:-1], ring[1:]):
        length = float(np.linalg.norm(b - a))
        count = int(length // spacing)
        if count < 2:
            continue
        direction = (b - a) / length
        outward = np.array([direction[1], -direction[0]])  # right of a CCW ring
        yaw = math.atan2(direction[1], direction[0])
        for k in range(1, count):
            foot = a + direction * (k * length / count) + outward * 0.12
            ribs.append(box((foot[0], foot[1], 0.5 * height), (0.35, 0.24, height), yaw))
    return ribs


def heightfield(xs: np.ndarray, ys: np.ndarray, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Vertices and faces of a regular grid surface; z has shape (len(ys), len(xs))."""
    gx, gy = np.meshgrid(xs, ys)
    vertices = np.column_stack([gx.ravel(), gy.ravel(), z.ravel()])
    nx = len(xs)
    i, j = np.meshgrid(np.arange(len(ys) - 1), np.arange(nx - 1), indexing="ij")
    v00 = (i * nx + j).ravel()
    v01, v10, v11 = v00 + 1, v00 + nx, v00 + nx + 1
    faces = np.vstack([np.column_stack([v00, v01, v11]), np.column_stack([v00, v11, v10])])
    return vertices, faces


def curb_walls(area: shapely.Geometry, height: float) -> trimesh.Trimesh:
    """Vertical faces of ``height`` along every boundary of ``area``."""
    quads = []
    for line in _boundary_lines(area):
        coords = np.asarray(line.coords)
        for a, b in zip(coords[:-1], coords[1:]):
            quads.append([(*a, 0.0), (*b, 0.0), (*b, height), (*a, height)])
    if not quads:
        return trimesh.Trimesh()
    quads = np.asarray(quads)
    vertices = quads.reshape(-1, 3)
    base = np.arange(len(quads)) * 4
    faces = np.vstack([np.column_stack([base, base + 1, base + 2]), np.column_stack([base, base + 2, base + 3])])
    return trimesh.Trimesh(vertices, faces, process=False)


def _boundary_lines(area: shapely.Geometry):
    boundary = area.boundary
    return list(boundary.geoms) if hasattr(boundary, "geoms") else [boundary]
