"""Ray casting against the static BVH and the analytic vehicle boxes."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
import trimesh
from conftest import SCENE3
from shapely.geometry import Polygon

from ladfn_sumo.simulation.network import load_network
from ladfn_sumo.simulation.scenario import load_scenario
from ladfn_sumo.simulation.vehicles import VehicleBox
from ladfn_sumo.world.labels import Label
from ladfn_sumo.world.parts import Layout, SceneBuilder
from ladfn_sumo.world.static import WorldConfig, build_static_scene
from ladfn_sumo.world.world import CastingConfig, World, vehicle_parts


def _plane_and_box_world(engine: str) -> World:
    builder = SceneBuilder()
    plane = trimesh.Trimesh([[-100, -100, 0], [100, -100, 0], [100, 100, 0], [-100, 100, 0]], [[0, 1, 2], [0, 2, 3]])
    builder.add(plane, Label.ROAD)
    builder.add(trimesh.creation.box(extents=(4, 6, 10),
                                     transform=trimesh.transformations.translation_matrix((20, 0, 5))), Label.BUILDING)
    return World(builder.scene(Layout(Polygon(), Polygon())), CastingConfig(engine=engine))


def _unit(v):
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


@pytest.mark.parametrize("engine", ["open3d", "embree"])
def test_static_hits_match_analytic_plane_and_box_distances(engine):
    world = _plane_and_box_world(engine)
    rng = np.random.default_rng(0)
    origin = np.array([0.0, 0.0, 1.8])
    # Rays down onto the plane z = 0: t = 1.8 / -dz.
    down = _unit(np.column_stack([rng.uniform(-1, 1, 200), rng.uniform(-1, 1, 200), -rng.uniform(0.2, 1, 200)]))
    keep = np.abs(down[:, 1] / -down[:, 2] * 1.8) > 7  # stay clear of the box's shadow
    down = down[keep]
    hits = world.cast(np.broadcast_to(origin, down.shape), down, max_range=500)
    np.testing.assert_allclose(hits.distance, 1.8 / -down[:, 2], rtol=1e-5, atol=1e-4)
    assert (hits.label == Label.ROAD).all() and (hits.actor == -1).all()
    # Horizontal rays onto the box's face x = 18: t = 18 / dx.
    ang = np.radians(rng.uniform(-8, 8, 100))
    level = np.column_stack([np.cos(ang), np.sin(ang), np.zeros_like(ang)])
    hits = world.cast(np.broadcast_to(origin, level.shape), level, max_range=500)
    np.testing.assert_allclose(hits.distance, 18 / level[:, 0], rtol=1e-5, atol=1e-4)
    assert (hits.label == Label.BUILDING).all()


def test_hits_beyond_range_are_misses():
    world = _plane_and_box_world("open3d")
    hits = world.cast(np.array([[0.0, 0, 1.8]]), np.array([[1.0, 0, 0]]), max_range=10.0)
    assert np.isinf(hits.distance[0]) and hits.label[0] == Label.NONE


def test_vehicle_boxes_match_a_meshed_reference():
    """Analytic slab distances equal those of the same boxes as triangle meshes."""
    world = _plane_and_box_world("open3d")
    vehicles = [VehicleBox("car", 8.0, 3.0, 0.4, 4.5, 1.8, 1.5, 5.0),
                VehicleBox("van", -9.0, -2.0, -2.0, 5.8, 2.1, 2.6, 5.0)]
    world.set_vehicles(vehicles)
    reference = trimesh.util.concatenate([
        trimesh.creation.box(extents=2 * np.array(p[4:7]),
                             transform=trimesh.transformations.translation_matrix(p[:3])
                             @ trimesh.transformations.rotation_matrix(p[3], (0, 0, 1)))
        for v in vehicles for p in vehicle_parts(v)])
    rng = np.random.default_rng(1)
    az, el = rng.uniform(-math.pi, math.pi, 4000), np.radians(rng.uniform(-15, 15, 4000))
    dirs = np.column_stack([np.cos(az) * np.cos(el), np.sin(az) * np.cos(el), np.sin(el)])
    origins = np.broadcast_to([0.0, 0.0, 1.8], dirs.shape)
    hits = world.cast(origins, dirs, max_range=500)
    from trimesh.ray.ray_triangle import RayMeshIntersector

    loc, ray, _ = RayMeshIntersector(reference).intersects_location(origins, dirs, multiple_hits=False)
    on_vehicle = np.flatnonzero(hits.label == Label.VEHICLE)
    assert len(on_vehicle) > 200
    assert set(ray) == set(on_vehicle)
    expected = np.linalg.norm(loc - origins[ray], axis=1)
    np.testing.assert_allclose(hits.distance[ray], expected, atol=1e-6)
    names = np.array(hits.actor_ids)[hits.actor[on_vehicle]]
    side = np.where(dirs[on_vehicle, 0] > 0, "car", "van")
    assert (names == side).all()


def test_scene3_world_has_every_label_and_no_holes_under_the_road():
    scenario = load_scenario(SCENE3)
    scene = build_static_scene(load_network(scenario.net_file), scenario.additional_files, WorldConfig())
    present = set(np.unique(scene.labels))
    assert {Label.GROUND, Label.ROAD, Label.SIDEWALK, Label.BUILDING, Label.VEGETATION, Label.POLE} <= present
    world = World(scene)
    xy = np.column_stack([np.linspace(10, 300, 300), np.linspace(-5, 5, 300)])
    origins = np.column_stack([xy, np.full(300, 5.0)])
    hits = world.cast(origins, np.broadcast_to([0.0, 0, -1], origins.shape), max_range=10)
    assert (hits.label == Label.ROAD).all()
    assert np.abs(hits.distance - 5.0).max() < 0.1  # rough, but a road surface at z ~ 0


def test_world_geometry_depends_on_the_world_seed_only():
    scenario = load_scenario(SCENE3)
    network = load_network(scenario.net_file)
    a = build_static_scene(network, scenario.additional_files, WorldConfig(seed=0))
    b = build_static_scene(network, scenario.additional_files, WorldConfig(seed=0))
    c = build_static_scene(network, scenario.additional_files, WorldConfig(seed=1))
    np.testing.assert_array_equal(a.vertices, b.vertices)
    assert not np.array_equal(a.vertices, c.vertices)


def _road_with_shapes(tmp_path):
    """A 3-lane road (y in [-5.25, 5.25]) and shapes drawn onto it: a building over the
    right edge (1.25 m x 20 m on the road), a tree and a lamp on the lanes, one building clear."""
    from conftest import straight_network

    straight_network(tmp_path, length=120.0)
    poly = tmp_path / "p.poly.xml"
    poly.write_text(
        '<additional>'
        '<poly id="over" type="building" shape="30,-4 50,-4 50,-12 30,-12"><param key="height" value="9"/></poly>'
        '<poly id="clear" type="building" shape="60,-7 80,-7 80,-15 60,-15"/>'
        '<poi id="t_on_road" type="natural.tree" x="60" y="-4.6"/>'
        '<poi id="lamp_mid" type="highway.street_lamp" x="70" y="0"/>'
        '</additional>')
    return load_network(tmp_path / "n.net.xml"), (poly,)


def test_shapes_on_the_road_are_reported_and_clipped_by_default(tmp_path, caplog):
    network, additional = _road_with_shapes(tmp_path)
    with caplog.at_level("WARNING"):
        layout = build_static_scene(network, additional, WorldConfig()).layout
    found = {o.id: o for o in layout.overlaps}
    assert set(found) == {"over", "t_on_road", "lamp_mid"}
    assert found["over"].area == pytest.approx(25.0, rel=1e-3) and found["over"].action == "clipped"
    assert found["t_on_road"].action == found["lamp_mid"].action == "dropped"
    lines = [r.getMessage() for r in caplog.records]
    assert len(lines) == 3 and any("'over'" in line and "25.0 m^2" in line and "p.poly.xml" in line for line in lines)
    solid = {o.id: o for o in layout.obstacles}
    assert set(solid) == {"over", "clear"}  # the POIs on the lanes are gone
    assert solid["over"].footprint.intersection(layout.road).area < 1e-6  # clipped back to the road's edge
    assert solid["over"].footprint.area == pytest.approx(8 * 20 - 25.0, rel=1e-3)


def test_shapes_on_the_road_can_be_refused_or_kept(tmp_path):
    from ladfn_sumo.errors import ScenarioError

    network, additional = _road_with_shapes(tmp_path)
    with pytest.raises(ScenarioError,
                       match=r"p\.poly\.xml: polygon 'over' \(building\) overlaps the drivable road by 25\.0"):
        build_static_scene(network, additional, WorldConfig(overlaps="refuse"))
    layout = build_static_scene(network, additional, WorldConfig(overlaps="keep")).layout
    assert {o.action for o in layout.overlaps} == {"kept"}
    solid = {o.id: o for o in layout.obstacles}
    assert solid["over"].footprint.intersection(layout.road).area == pytest.approx(25.0, rel=1e-3)
    assert solid["lamp_mid"].footprint.contains(shapely.Point(70, 0))


def test_every_solid_part_of_a_shipped_scene_has_a_footprint():
    scenario = load_scenario(SCENE3)
    layout = build_static_scene(load_network(scenario.net_file), scenario.additional_files, WorldConfig()).layout
    labels = [o.label for o in layout.obstacles]
    assert labels.count("building") == len(layout.buildings) and labels.count("pole") == len(layout.poles)
    assert labels.count("tree") == len(layout.trees)
    trunks = [o.footprint for o in layout.obstacles if o.label == "tree"]
    assert trunks and all(0.11 < math.sqrt(t.area / math.pi) < 0.3 for t in trunks)  # the meshes' 0.12-0.3 m trunks
    assert not layout.overlaps
