"""Mesh primitives of the static world, each built with trimesh.

Sizes are drawn from ranges typical of European streets; every random draw takes an
explicit ``numpy.random.Generator`` so a world is a pure function of its seed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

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
    mesh = trimesh.util.concatenate([trunk, crown])
    mesh.metadata["trunk_radius"] = trunk_r  # [m] what a car would hit
    return mesh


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


def building(footprint: Polygon, height: float, ground: float, rng: np.random.Generator,
             detail: bool = True) -> trimesh.Trimesh:
    """The footprint extruded to ``height``; with ``detail``, facades as a LIDAR sees a
    real street: piers and floor bands standing proud of window recesses, sometimes
    balconies, so walls carry vertical and horizontal edges and no facade is one plane."""
    footprint = shapely.geometry.polygon.orient(footprint, sign=1.0)
    style = FacadeStyle.draw(rng) if detail else None
    core = footprint.buffer(-style.recess, join_style="mitre") if style else footprint
    if style is None or core.is_empty or core.geom_type != "Polygon":
        parts, style = [trimesh.creation.extrude_polygon(footprint, height)], None
    else:
        parts = [trimesh.creation.extrude_polygon(core, height)]
        ring = np.asarray(footprint.exterior.coords)
        for a, b in zip(ring[:-1], ring[1:]):
            parts += _facade(a, b, height, style, rng)
    mesh = trimesh.util.concatenate(parts)
    mesh.apply_translation((0, 0, ground))
    return mesh


@dataclass(frozen=True)
class FacadeStyle:
    floor: float  # [m] storey height
    bay: float  # [m] pier spacing
    pier: float  # [m] pier width
    recess: float  # [m] window depth behind the facade line
    band: float  # [m] height of the floor bands (spandrels)
    balconies: bool

    @classmethod
    def draw(cls, rng: np.random.Generator) -> "FacadeStyle":
        return cls(floor=rng.uniform(2.9, 3.5), bay=rng.uniform(2.4, 3.8), pier=rng.uniform(0.5, 1.1),
                   recess=rng.uniform(0.15, 0.35), band=rng.uniform(0.7, 1.1), balconies=bool(rng.uniform() < 0.35))


def _facade(a: np.ndarray, b: np.ndarray, height: float, style: FacadeStyle, rng) -> list[trimesh.Trimesh]:
    """Boxes along one wall from a to b (footprint ring counter-clockwise)."""
    length = float(np.linalg.norm(b - a))
    if length < 2 * style.pier:
        return []
    along = (b - a) / length
    outward = np.array([along[1], -along[0]])  # right of a CCW ring
    yaw = math.atan2(along[1], along[0])
    inner = -0.5 * style.recess * outward  # box centres sit inside the facade line
    parts = []
    bays = max(1, int(round(length / style.bay)))
    for i in range(bays + 1):
        s = np.clip(i * length / bays, 0.5 * style.pier, length - 0.5 * style.pier)
        foot = a + along * s + inner
        parts.append(box((foot[0], foot[1], 0.5 * height), (style.pier, style.recess, height), yaw))
    middle = 0.5 * (a + b) + inner
    levels = np.arange(0.0, height - 0.5 * style.floor, style.floor)
    for z in levels:
        band = min(style.band if z > 0 else 0.6, height - z)
        parts.append(box((middle[0], middle[1], z + 0.5 * band), (length, style.recess, band), yaw))
    parts.append(box((middle[0], middle[1], height - 0.4), (length, style.recess, 0.8), yaw))  # parapet
    if style.balconies:
        width = 0.8 * length / bays
        for z in levels[1:]:
            for i in range(bays):
                if rng.uniform() < 0.5:
                    foot = a + along * ((i + 0.5) * length / bays) + outward * 0.6
                    parts.append(box((foot[0], foot[1], z + style.band - 0.1), (width, 1.2, 0.2), yaw))
                    rail = foot + outward * 0.55
                    parts.append(box((rail[0], rail[1], z + style.band + 0.5), (width, 0.06, 0.9), yaw))
    return parts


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
