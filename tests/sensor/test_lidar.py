"""The 16-channel LIDAR: geometry of a sweep, labels, rolling shutter, determinism."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh
from conftest import SCENE3
from shapely.geometry import Polygon

from ladfn_sumo.cosim import CoSimulation
from ladfn_sumo.geometry import planar_pose, transform_points
from ladfn_sumo.sensor.lidar import Lidar, LidarConfig
from ladfn_sumo.simulation.scenario import load_scenario
from ladfn_sumo.simulation.scripted import ScriptedEgo
from ladfn_sumo.world.labels import Label
from ladfn_sumo.world.parts import Layout, SceneBuilder
from ladfn_sumo.world.world import World


def _room(size: float) -> World:
    """The inside of a box: every ray hits a wall."""
    builder = SceneBuilder()
    room = trimesh.creation.box(extents=(size, size, size))
    room.invert()
    builder.add(room, Label.BUILDING)
    return World(builder.scene(Layout(Polygon(), Polygon())))


def _exact(**overrides) -> LidarConfig:
    return LidarConfig(noise_std=0.0, random_phase=False, **overrides)


def test_a_sweep_has_16_rings_of_1875_columns_30000_rays():
    lidar = Lidar(_exact(), _room(40.0), np.random.default_rng(0))
    scan = lidar.scan(np.eye(4), np.eye(4))
    assert len(scan) == 30_000
    assert np.bincount(scan.ring).tolist() == [1875] * 16
    elevation = np.degrees(np.arcsin(scan.points[:, 2] / np.linalg.norm(scan.points, axis=1)))
    for ring in range(16):
        np.testing.assert_allclose(elevation[scan.ring == ring], -15 + 2 * ring, atol=1e-3)
    assert scan.time.min() == 0.0 and scan.time.max() < 1.0
    assert np.all(np.diff(scan.time) >= 0)  # firing order


def test_range_limits_the_sweep():
    lidar = Lidar(_exact(range=25.0), _room(40.0), np.random.default_rng(0))
    distance = np.linalg.norm(lidar.scan(np.eye(4), np.eye(4)).points, axis=1)
    assert distance.max() <= 25.0 and len(distance) < 30_000  # the room's corners are beyond 25 m
    far = Lidar(_exact(range=15.0), _room(40.0), np.random.default_rng(0))
    assert len(far.scan(np.eye(4), np.eye(4))) == 0  # every wall is 20 m or more away


def test_noise_has_the_configured_spread():
    lidar = Lidar(LidarConfig(noise_std=0.05, random_phase=False), _room(40.0), np.random.default_rng(0))
    noisy = lidar.scan(np.eye(4), np.eye(4))
    exact = Lidar(_exact(), _room(40.0), np.random.default_rng(0)).scan(np.eye(4), np.eye(4))
    error = np.linalg.norm(noisy.points, axis=1) - np.linalg.norm(exact.points, axis=1)
    assert error.std() == pytest.approx(0.05, rel=0.05)


def test_rolling_shutter_skews_a_moving_scan_and_not_a_still_one():
    world = _room(40.0)
    start, end = np.eye(4), planar_pose(1.5, 0.0, 0.2)  # 15 m/s and a turn
    scans = {}
    for shutter in (True, False):
        lidar = Lidar(_exact(rolling_shutter=shutter), world, np.random.default_rng(0))
        scans[shutter, "moving"] = lidar.scan(start, end)
        scans[shutter, "still"] = lidar.scan(end, end)
    still = np.abs(scans[True, "still"].points - scans[False, "still"].points).max()
    assert still < 1e-9
    moving = np.linalg.norm(scans[True, "moving"].points - scans[False, "moving"].points, axis=1)
    assert moving.max() > 1.0
    # The skew grows towards the start of the sweep, when the pose was furthest from the end.
    early, late = scans[True, "moving"].time < 0.1, scans[True, "moving"].time > 0.9
    assert moving[early].mean() > 5 * moving[late].mean()


def test_each_column_is_cast_from_its_own_pose():
    world = _room(40.0)
    start, end = np.eye(4), planar_pose(1.0, 0.0, 0.0)
    lidar = Lidar(_exact(), world, np.random.default_rng(0))
    scan = lidar.scan(start, end)
    # Put each point back in the world with the pose at its firing time: all lie on the walls.
    origin = np.column_stack([scan.time, np.zeros((len(scan), 2))])
    world_points = scan.points + origin
    on_wall = np.isclose(np.abs(world_points).max(axis=1), 20.0, atol=1e-3)
    assert on_wall.all()


@pytest.fixture(scope="module")
def scene3_sweeps():
    scenario = load_scenario(SCENE3)
    sweeps = []
    for _ in range(2):
        with CoSimulation(scenario, seed=5) as sim:
            box = sim.start()
            s0, y = sim.frame.to_frenet(np.array([[box.x, box.y]]))[0]
            ego = ScriptedEgo(sim.frame, s0, y, 8.0)
            for k in range(1, 11):
                tick = sim.tick(ego.pose(0.1 * k))
            sweeps.append((tick, sim.sensor_pose(sim.ego_pose)))
    return sweeps


def test_vehicle_points_carry_the_id_of_the_vehicle_they_lie_on(scene3_sweeps):
    tick, sensor = scene3_sweeps[0]
    scan = tick.scan
    vehicle = scan.label == Label.VEHICLE
    assert vehicle.sum() > 200
    assert (scan.actor[vehicle] >= 0).all() and (scan.actor[~vehicle] == -1).all()
    boxes = {v.id: v for v in tick.traffic}
    world = transform_points(sensor, scan.points[vehicle])  # the ego moved during the sweep:
    for point, actor in zip(world, scan.actor[vehicle]):  # allow its 0.8 m of travel
        box = boxes[scan.actor_ids[actor]]
        c, s = np.cos(box.yaw), np.sin(box.yaw)
        dx, dy = point[0] - box.x, point[1] - box.y
        along, across = c * dx + s * dy, -s * dx + c * dy
        assert abs(along) < box.length / 2 + 1.0 and abs(across) < box.width / 2 + 0.3
        assert point[2] < box.height + 0.1
    assert set(np.array(scan.actor_ids)[np.unique(scan.actor[vehicle])]) == {"van", "car"}


def test_static_labels_match_the_scene(scene3_sweeps):
    scan = scene3_sweeps[0][0].scan
    counts = np.bincount(scan.label, minlength=8)
    for label in (Label.GROUND, Label.ROAD, Label.SIDEWALK, Label.BUILDING, Label.VEGETATION, Label.POLE):
        assert counts[label] > 0, label.name
    # Buildings stand on the left (north) of the ego in scene 3.
    assert np.median(scan.points[scan.label == Label.BUILDING, 1]) > 5


def test_same_seed_same_sweep(scene3_sweeps):
    (a, _), (b, _) = scene3_sweeps
    np.testing.assert_array_equal(a.scan.points, b.scan.points)
    np.testing.assert_array_equal(a.scan.label, b.scan.label)
    assert a.traffic == b.traffic
