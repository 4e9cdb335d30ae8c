"""The static world, built once from a scenario's SUMO files.

- Terrain: one height field over the network's bounds plus a margin. Road (lanes and
  junctions) at z = 0 with ``road_roughness``, sidewalks raised by ``curb_height`` with
  vertical curb faces at the road's border, ground beside them at ``ground_height`` with
  ``ground_roughness`` and a gentle swell. A perfectly flat, regular ground would mislead
  ICP (its rings move with the sensor), so none of these is flat.
- SUMO polygons and POIs from the additional files (the formats ``polyconvert`` writes
  from OpenStreetMap, ``--all-attributes`` keeping the tags):

  ==========================================  =======================================
  polygon/POI ``type``                        mesh
  ==========================================  =======================================
  ``building*``                               footprint extruded to the ``height``
                                              param (or ``building:levels`` x 3 m)
  contains forest, wood, park, vegetation,    trees scattered inside, about one per
  scrub, tree (polygon)                       ``tree_spacing``^2
  POI containing tree                         one tree
  POI containing pole, lamp, light, sign      one lamp post
  anything else                               nothing (plain ground)
  ==========================================  =======================================

- A network without any of these gets a seeded procedural dressing (``dressing.py``)
  so any SUMO road runs.

Data checks: a polygon or POI that overlaps the drivable road (lanes and junctions) is
reported, one line each (file, id, overlap area), and counted in the layout; by
``overlaps`` it is clipped back to the road's edge (``clip``, the default: a POI on the
road is dropped), refused (``refuse``: the run stops before SUMO starts) or kept as drawn
(``keep``). Every solid part's footprint (building, tree trunk, pole) is an ``Obstacle``
of the layout, for the loop's static collision test.
"""

from __future__ import annotations

import logging
import math
import zlib
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import numpy as np
import shapely
import shapely.ops
from pydantic import BaseModel, ConfigDict, Field
from shapely.geometry import LineString, Point, Polygon

from ladfn_sumo.errors import ScenarioError
from ladfn_sumo.simulation.network import RoadNetwork
from ladfn_sumo.simulation.scenario import parse_xml
from ladfn_sumo.world import meshes
from ladfn_sumo.world.dressing import dress
from ladfn_sumo.world.labels import Label
from ladfn_sumo.world.parts import (
    Layout,
    Overlap,
    SceneBuilder,
    StaticScene,
    add_building,
    add_pole,
    add_tree,
    fill_with_trees,
)

log = logging.getLogger(__name__)
MIN_OVERLAP = 0.01  # [m^2] smaller overlaps of a polygon with the road are drawing noise


class WorldConfig(BaseModel):
    model_config = ConfigDict(extra="forbid")

    seed: int = 0  # the world's own seed: one scene, one geometry, whatever the run seed
    margin: float = Field(45.0, ge=0.0)  # [m] terrain beyond the network's bounds
    grid: float = Field(0.5, gt=0.05, le=5.0)  # [m] terrain grid spacing
    road_roughness: float = Field(0.01, ge=0.0)  # [m] std of road surface height
    ground_roughness: float = Field(0.03, ge=0.0)  # [m] std of terrain height
    ground_height: float = 0.08  # [m] terrain level beside the sidewalks
    swell: float = Field(0.1, ge=0.0)  # [m] amplitude of the terrain's long waves
    sidewalk_width: float = Field(3.0, ge=0.0)  # [m]
    curb_height: float = Field(0.15, ge=0.0)  # [m]
    facade_detail: bool = True  # piers, floor bands, window recesses, balconies
    tree_spacing: float = Field(7.0, gt=0.5)  # [m] in vegetation polygons
    default_building_height: float = Field(12.0, gt=0.0)  # [m] when a polygon has none
    # auto: procedural buildings, trees and lamps when the files bring no shapes
    dressing: Literal["auto", "always", "never"] = "auto"
    overlaps: Literal["clip", "refuse", "keep"] = "clip"  # shapes drawn onto the drivable road


@dataclass(frozen=True)
class Shape:
    """A polygon (``points`` with 3+ rows) or POI (one row) from an additional file."""

    id: str
    type: str
    points: np.ndarray  # (n, 2)
    params: dict[str, str]
    source: Path | None = None  # the additional file it came from


def build_static_scene(network: RoadNetwork, additional: tuple[Path, ...], config: WorldConfig) -> StaticScene:
    rng = np.random.default_rng(config.seed)
    road, sidewalk = paved_areas(network, config)
    layout = Layout(road=road, sidewalk=sidewalk)
    builder = SceneBuilder()
    shapes = [shape for path in additional for shape in read_shapes(path)]
    _terrain(builder, _bounds(network, shapes), road, sidewalk, config, rng)
    builder.add(meshes.curb_walls(road, config.curb_height), Label.SIDEWALK)
    placed = _place_shapes(builder, layout, shapes, config)
    if config.dressing == "always" or (config.dressing == "auto" and not placed):
        dress(builder, layout, config.ground_height - 0.3, config.facade_detail, rng)
    return builder.scene(layout)


def paved_areas(network: RoadNetwork, config: WorldConfig) -> tuple[shapely.Geometry, shapely.Geometry]:
    """The drivable road (car lanes + junctions) and the sidewalks around it."""
    car, other = [], []
    for lane in network.lanes:
        strip = LineString(lane.shape).buffer(0.5 * lane.width, cap_style="flat", join_style="round")
        (car if lane.drivable else other).append(strip)
    car += [Polygon(j).buffer(0) for j in network.junctions]
    road = shapely.union_all(car).buffer(0.01).buffer(-0.01)  # close slivers between lanes
    walk = shapely.union_all(other + [road.buffer(config.sidewalk_width, join_style="mitre")])
    return road, walk.difference(road)


def _bounds(network: RoadNetwork, shapes: list[Shape]) -> tuple[float, float, float, float]:
    """The network's bounds grown to hold every shape."""
    corners = [np.reshape(network.bounds, (2, 2))] + [s.points for s in shapes]
    points = np.vstack(corners)
    return (*points.min(axis=0), *points.max(axis=0))


def _terrain(builder, bounds, road, sidewalk, config, rng) -> None:
    xmin, ymin, xmax, ymax = bounds
    m, g = config.margin, config.grid
    xs = np.arange(xmin - m, xmax + m + g, g)
    ys = np.arange(ymin - m, ymax + m + g, g)
    gx, gy = np.meshgrid(xs, ys)
    on_road = shapely.contains_xy(road, gx, gy)
    on_walk = shapely.contains_xy(sidewalk, gx, gy) & ~on_road
    z = config.ground_height + _swell(gx, gy, config.swell, rng)
    z += rng.normal(0.0, config.ground_roughness, gx.shape)
    paved_noise = rng.normal(0.0, config.road_roughness, gx.shape)
    z = np.where(on_walk, config.curb_height + paved_noise, z)
    z = np.where(on_road, paved_noise, z)
    vertices, faces = meshes.heightfield(xs, ys, z)
    zone = np.where(on_road, Label.ROAD, np.where(on_walk, Label.SIDEWALK, Label.GROUND)).ravel()
    # A face takes the label most of its corners have: the curb seam stays thin.
    corner = zone[faces]
    labels = np.where(corner[:, 0] == corner[:, 1], corner[:, 0], corner[:, 2])
    builder.add_arrays(vertices, faces, labels.astype(np.uint8))


def _swell(x: np.ndarray, y: np.ndarray, amplitude: float, rng) -> np.ndarray:
    """Long waves (30-80 m) in random directions: terrain is never a plane."""
    out = np.zeros_like(x)
    for _ in range(3):
        angle, wavelength, phase = rng.uniform(0, math.pi), rng.uniform(30, 80), rng.uniform(0, 2 * math.pi)
        out += np.sin((x * math.cos(angle) + y * math.sin(angle)) * 2 * math.pi / wavelength + phase)
    return amplitude / 3.0 * out


def read_shapes(path: Path) -> list[Shape]:
    """Polygons and POIs of a SUMO additional file."""
    shapes = []
    for element in parse_xml(path, "additional file"):
        if element.tag not in ("poly", "poi"):
            continue
        params = {p.get("key", ""): p.get("value", "") for p in element.findall("param")}
        try:
            if element.tag == "poly":
                points = [tuple(map(float, xy.split(",")[:2])) for xy in element.get("shape", "").split()]
            else:
                points = [(float(element.get("x")), float(element.get("y")))]
        except (TypeError, ValueError):
            raise ScenarioError(path,
                                f"{element.tag} {element.get('id')!r} has an unreadable position or shape") from None
        shapes.append(Shape(element.get("id", ""), element.get("type", "").lower(), np.array(points), params, path))
    return shapes


VEGETATION_WORDS = ("forest", "wood", "park", "vegetation", "scrub", "tree")
POLE_WORDS = ("pole", "lamp", "light", "sign")


def _place_shapes(builder: SceneBuilder, layout: Layout, shapes: list[Shape], config: WorldConfig) -> int:
    """Meshes for every recognised shape (checked against the road first); returns how many were placed."""
    placed = 0
    base = config.ground_height - 0.3  # sink objects a little: no gap under them
    for shape in shapes:
        kind, footprint = recognise(shape)
        if kind is None:
            continue
        footprint = _on_road(layout, shape, footprint, config)
        if footprint is None or footprint.is_empty:
            continue
        rng = np.random.default_rng([config.seed, zlib.crc32(shape.id.encode())])
        if kind in ("tree", "pole"):
            x, y = shape.points[0]
            if kind == "tree":
                add_tree(builder, layout, x, y, base, rng, shape.id)
            else:
                add_pole(builder, layout, x, y, base, _towards_road(layout.road, x, y), rng, shape.id)
        elif kind == "building":
            height = building_height(shape, config.default_building_height) + 0.3
            add_building(builder, layout, footprint, height, base, config.facade_detail, rng, shape.id)
        else:
            fill_with_trees(builder, layout, footprint, config.tree_spacing, base, rng, shape.id)
        placed += 1
    return placed


def recognise(shape: Shape) -> tuple[str | None, shapely.Geometry | None]:
    """What the world makes of a shape (building, vegetation, tree, pole or None) and its footprint."""
    if len(shape.points) == 1:
        kind = "tree" if "tree" in shape.type else "pole" if any(w in shape.type for w in POLE_WORDS) else None
        radius = 0.3 if kind == "tree" else 0.09  # the thickest trunk, a mast
        return (kind, Point(*shape.points[0]).buffer(radius)) if kind else (None, None)
    if len(shape.points) >= 3:
        kind = ("building" if shape.type.startswith("building") else
                "vegetation" if any(word in shape.type for word in VEGETATION_WORDS) else None)
        polygon = Polygon(shape.points).buffer(0)
        return (kind, polygon) if kind and not polygon.is_empty else (None, None)
    return None, None


def check_overlaps(network: RoadNetwork, additional: tuple[Path, ...], config: WorldConfig) -> list[Overlap]:
    """The data check alone (no meshes): the shapes the world would clip, refuse or keep, each reported."""
    road, sidewalk = paved_areas(network, config)
    layout = Layout(road=road, sidewalk=sidewalk)
    for shape in (shape for path in additional for shape in read_shapes(path)):
        kind, footprint = recognise(shape)
        if kind is not None:
            _on_road(layout, shape, footprint, config)
    return layout.overlaps


def _on_road(layout: Layout, shape: Shape, footprint, config: WorldConfig):
    """The shape's footprint as the data check leaves it: unchanged when clear of the road
    (or kept), the part off the road when clipped, None when dropped; refused: a ScenarioError."""
    area = footprint.intersection(layout.road).area
    if area < MIN_OVERLAP:
        return footprint
    poi = len(shape.points) == 1
    source = str(shape.source or "additional file")
    what = f"{'POI' if poi else 'polygon'} {shape.id!r} ({shape.type})"
    if config.overlaps == "refuse":
        raise ScenarioError(source, f"{what} overlaps the drivable road by {area:.1f} m^2; move it off the road, "
                                    "or set world.overlaps: clip")
    action = "kept" if config.overlaps == "keep" else "dropped" if poi else "clipped"
    layout.overlaps.append(Overlap(source, shape.id, shape.type, float(area), action))
    log.warning(f"warning: {source}: {what} overlaps the drivable road by {area:.1f} m^2; "
                f"{'kept as drawn' if action == 'kept' else 'dropped' if poi else 'clipped to the road edge'}")
    if action == "kept":
        return footprint
    if poi:
        return None
    return footprint.difference(layout.road)


def building_height(shape: Shape, default: float) -> float:
    """[m] from the ``height`` param ("12", "12 m"), else ``building:levels`` x 3 m."""
    for key, scale in (("height", 1.0), ("building:levels", 3.0)):
        raw = shape.params.get(key, "").replace("m", "").strip()
        try:
            value = float(raw) * scale
        except ValueError:
            continue
        if value > 0:
            return value
    return default


def _towards_road(road: shapely.Geometry, x: float, y: float) -> float:
    _, nearest = shapely.ops.nearest_points(Point(x, y), road)
    return math.atan2(nearest.y - y, nearest.x - x)
