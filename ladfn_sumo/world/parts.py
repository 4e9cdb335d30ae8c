"""The parts every static world is made of, whoever places them (the SUMO files' shapes
in ``static``, the procedural dressing in ``dressing``): a builder collecting labelled
meshes, the top-view layout, and the solid parts' footprints for the collision test."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import shapely
import trimesh
from shapely.geometry import Point, Polygon

from ladfn_sumo.world import meshes
from ladfn_sumo.world.labels import Label


@dataclass(frozen=True)
class Obstacle:
    """The 2-D footprint of a solid static part, what a car cannot drive through."""

    label: str  # building, tree, pole
    id: str  # the polygon's or POI's id; dressing:<n> for procedural parts
    footprint: Polygon


@dataclass(frozen=True)
class Overlap:
    """A shape of the additional files drawn onto the drivable road."""

    source: str
    id: str
    type: str
    area: float  # [m^2]; a POI's footprint
    action: str  # clipped, dropped, kept


@dataclass
class Layout:
    """What a top view draws: the 2-D footprint of every static part."""

    road: shapely.Geometry
    sidewalk: shapely.Geometry
    buildings: list[Polygon] = field(default_factory=list)
    vegetation: list[Polygon] = field(default_factory=list)
    trees: list[tuple[float, float, float]] = field(default_factory=list)  # x, y, crown radius
    poles: list[tuple[float, float]] = field(default_factory=list)
    obstacles: list[Obstacle] = field(default_factory=list)
    overlaps: list[Overlap] = field(default_factory=list)

    def structure_area(self) -> shapely.Geometry:
        """Where the feature-rich structure stands (buildings, trees, poles)."""
        parts = list(self.buildings) + [Point(x, y).buffer(r) for x, y, r in self.trees]
        parts += [Point(x, y).buffer(0.5) for x, y in self.poles]
        return shapely.union_all(parts) if parts else Polygon()


@dataclass(frozen=True)
class StaticScene:
    vertices: np.ndarray  # (n, 3) [m]
    faces: np.ndarray  # (m, 3)
    labels: np.ndarray  # (m,) uint8, a Label per face
    layout: Layout


class SceneBuilder:
    """Collects labelled meshes; ``scene()`` joins them into one vertex/face array."""

    def __init__(self) -> None:
        self._parts: list[tuple[np.ndarray, np.ndarray, int]] = []

    def add(self, mesh: trimesh.Trimesh, label: Label) -> None:
        if len(mesh.faces):
            self.add_arrays(np.asarray(mesh.vertices), np.asarray(mesh.faces), label)

    def add_arrays(self, vertices: np.ndarray, faces: np.ndarray, labels) -> None:
        self._parts.append((vertices, faces, labels))

    def scene(self, layout: Layout) -> StaticScene:
        vertices, faces, labels, offset = [], [], [], 0
        for v, f, lab in self._parts:
            vertices.append(v)
            faces.append(f + offset)
            labels.append(np.broadcast_to(np.asarray(lab, dtype=np.uint8), (len(f),)))
            offset += len(v)
        return StaticScene(np.vstack(vertices), np.vstack(faces), np.concatenate(labels), layout)


def add_building(builder, layout, polygon: Polygon, height: float, base: float, detail: bool, rng,
                 ident: str = "") -> None:
    for part in getattr(polygon, "geoms", [polygon]):
        builder.add(meshes.building(part, height, base, rng, detail), Label.BUILDING)
        layout.buildings.append(part)
        layout.obstacles.append(Obstacle("building", ident or f"dressing:{len(layout.obstacles)}", part))


def add_tree(builder, layout, x: float, y: float, base: float, rng, ident: str = "") -> None:
    mesh = meshes.tree(x, y, base, rng)
    builder.add(mesh, Label.VEGETATION)
    layout.trees.append((x, y, 0.5 * float(np.ptp(mesh.vertices[:, 0]))))
    trunk = Point(x, y).buffer(mesh.metadata["trunk_radius"], 8)
    layout.obstacles.append(Obstacle("tree", ident or f"dressing:{len(layout.obstacles)}", trunk))


def add_pole(builder, layout, x: float, y: float, base: float, towards: float, rng, ident: str = "") -> None:
    builder.add(meshes.pole(x, y, base, towards, rng), Label.POLE)
    layout.poles.append((x, y))
    layout.obstacles.append(Obstacle("pole", ident or f"dressing:{len(layout.obstacles)}", Point(x, y).buffer(0.09, 8)))


def fill_with_trees(builder, layout, polygon: Polygon, spacing: float, base: float, rng, ident: str = "") -> None:
    """Trees on a jittered grid inside a vegetation polygon."""
    layout.vegetation.extend(getattr(polygon, "geoms", [polygon]))
    xmin, ymin, xmax, ymax = polygon.bounds
    gx, gy = np.meshgrid(np.arange(xmin, xmax, spacing), np.arange(ymin, ymax, spacing))
    x = gx.ravel() + rng.uniform(0, spacing, gx.size)
    y = gy.ravel() + rng.uniform(0, spacing, gy.size)
    for k, (px, py) in enumerate(zip(x, y)):
        if polygon.contains(Point(px, py)):
            add_tree(builder, layout, px, py, base, rng, f"{ident}:{k}" if ident else "")


class StaticFootprints:
    """The solid static parts' footprints (buildings, tree trunks, poles), indexed once: the
    world does not move, so the loop's collision test asks this value, never the layout."""

    def __init__(self, obstacles: list[Obstacle]) -> None:
        self.obstacles = tuple(obstacles)
        self._index = shapely.STRtree([o.footprint for o in self.obstacles])

    def struck(self, footprint: Polygon) -> Obstacle | None:
        """The first obstacle (in the layout's order) that ``footprint`` touches, or None."""
        hits = self._index.query(footprint, predicate="intersects")
        return self.obstacles[int(np.min(hits))] if len(hits) else None
