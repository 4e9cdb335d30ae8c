"""The compiled LOAM registration against independent checks: a known rigid motion of a
synthetic scene, brute-force nearest neighbours, numpy's eigen-decomposition, scipy's
rotations."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh
from scipy.spatial import cKDTree
from scipy.spatial.transform import Rotation
from shapely.geometry import Polygon

from ladfn_sumo.geometry import planar_pose
from ladfn_sumo.odometry.loam import LoamOdometry, LoamSettings
from ladfn_sumo.odometry.registration import deskew_to_world
from ladfn_sumo.odometry.voxel_map import PER_CELL, VALID, VoxelMap, eigh3
from ladfn_sumo.sensor.lidar import Lidar, LidarConfig
from ladfn_sumo.world.labels import Label
from ladfn_sumo.world.parts import Layout, SceneBuilder
from ladfn_sumo.world.world import World


def _yard() -> World:
    """A 60 x 40 m yard: ground, four walls 8 m high and boxes standing on the ground, so
    that planes and edges constrain all six degrees of freedom."""
    builder = SceneBuilder()
    builder.add(trimesh.creation.box(extents=(60.0, 40.0, 0.2), transform=_at(0, 0, -0.1)), Label.GROUND)
    for x, y, ex, ey in ((0, 20, 60, 0.4), (0, -20, 60, 0.4), (30, 0, 0.4, 40), (-30, 0, 0.4, 40)):
        builder.add(trimesh.creation.box(extents=(ex, ey, 8.0), transform=_at(x, y, 4.0)), Label.BUILDING)
    rng = np.random.default_rng(7)
    for x, y in rng.uniform((-25, -15), (25, 15), (12, 2)):
        size = rng.uniform(1.0, 3.0, 3)
        builder.add(trimesh.creation.box(extents=size, transform=_at(x, y, size[2] / 2) @ _turn(rng.uniform(0, 3))),
                    Label.BUILDING)
    return World(builder.scene(Layout(Polygon(), Polygon())))


def _at(x: float, y: float, z: float) -> np.ndarray:
    return trimesh.transformations.translation_matrix((x, y, z))


def _turn(yaw: float) -> np.ndarray:
    return trimesh.transformations.rotation_matrix(yaw, (0, 0, 1))


def _register_jump(motion: np.ndarray) -> np.ndarray:
    """A sweep at rest in the yard, then one from ``motion`` away (both without rolling
    shutter, the estimator told not to deskew): the second estimated pose."""
    lidar = Lidar(LidarConfig(noise_std=0.0, random_phase=False, rolling_shutter=False), _yard(),
                  np.random.default_rng(0))
    odometry = LoamOdometry(LoamSettings(deskew="off"), lidar.config)
    start = planar_pose(-5.0, 2.0, 0.3, z=1.8)
    for pose in (start, start @ motion):
        scan = lidar.scan(pose, pose)
        estimate = odometry.register(scan.points, scan.time, scan.ring)
    return estimate


def test_a_known_rigid_motion_is_recovered_to_millimetres_and_milliradians():
    motion = np.eye(4)
    motion[:3, :3] = Rotation.from_euler("xyz", [0.001, -0.001, 0.03]).as_matrix()  # a car's motion in 0.1 s
    motion[:3, 3] = (0.45, -0.12, 0.01)
    estimate = _register_jump(motion)
    assert np.linalg.norm(estimate[:3, 3] - motion[:3, 3]) < 0.005
    assert np.linalg.norm(Rotation.from_matrix(motion[:3, :3].T @ estimate[:3, :3]).as_rotvec()) < 0.001


def test_registration_is_deterministic():
    motion = planar_pose(0.3, 0.05, 0.02)
    np.testing.assert_array_equal(_register_jump(motion), _register_jump(motion))


def test_pairs_are_the_nearest_map_points_within_reach():
    rng = np.random.default_rng(3)
    points = rng.uniform(-5, 5, (4000, 3))
    layer = VoxelMap(0.25, 1.0, 20, lines=True, dominance=1.0, max_age=1000)  # every neighbourhood a "line"
    layer.add(points)
    mapped = layer.flat_points()[_ids(layer)]
    query = rng.uniform(-5, 5, (500, 3))
    ids = layer.pair(query, 1.0, sweep=0)
    distance, nearest = cKDTree(mapped).query(query, distance_upper_bound=1.0)
    paired = ids >= 0  # the edge map pairs with the nearest point if its neighbourhood is a line
    assert paired.mean() > 0.95
    found = np.linalg.norm(layer.flat_points()[ids[paired]] - query[paired], axis=1)
    np.testing.assert_allclose(found, distance[paired], atol=1e-12)
    assert len(mapped) == len(np.unique(np.floor(points / 0.25), axis=0))  # one point per voxel


def test_a_plane_patch_gets_its_normal_and_a_line_its_direction():
    rng = np.random.default_rng(4)
    normal = np.array([0.2, -0.3, 0.93])
    normal /= np.linalg.norm(normal)
    u = np.cross(normal, [1.0, 0.0, 0.0])
    u /= np.linalg.norm(u)
    v = np.cross(normal, u)
    plane = rng.uniform(-3, 3, (3000, 2)) @ np.vstack([u, v])
    planes = VoxelMap(0.25, 1.0, 20, lines=False, dominance=0.05, max_age=1000)
    planes.add(plane)
    ids = planes.pair(plane[:50], 1.0, sweep=0)
    assert (ids >= 0).all()
    assert np.abs(np.abs(planes.flat_axis()[ids] @ normal) - 1.0).max() < 1e-6
    direction = np.array([0.6, 0.0, 0.8])
    line = np.outer(np.linspace(-4, 4, 200), direction) + rng.normal(0, 0.01, (200, 3))
    lines = VoxelMap(0.25, 1.0, 20, lines=True, dominance=3.0, max_age=1000)
    lines.add(line)
    ids = lines.pair(line[80:120], 1.0, sweep=0)
    assert (ids >= 0).all() and (lines.state.flat[ids] == VALID).all()
    assert np.abs(np.abs(lines.flat_axis()[ids] @ direction) - 1.0).max() < 1e-3


def test_eigh3_matches_numpy():
    rng = np.random.default_rng(5)
    for _ in range(200):
        a = rng.normal(size=(3, 3))
        a = a @ a.T
        values, vectors = eigh3(a)
        expected = np.linalg.eigvalsh(a)
        np.testing.assert_allclose(values, expected, rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(vectors @ np.diag(values) @ vectors.T, a, atol=1e-9)


def test_deskew_matches_scipy_rotations():
    rng = np.random.default_rng(6)
    points, times = rng.normal(0, 10, (100, 3)), rng.random(100)
    rotvec, trans = np.array([0.01, -0.02, 0.05]), np.array([0.8, 0.1, -0.02])
    pose = planar_pose(5.0, 6.0, 0.3, z=1.0)
    moved = Rotation.from_rotvec(times[:, None] * rotvec).apply(points) + (times - 1.0)[:, None] * trans
    end = Rotation.from_rotvec(rotvec).inv().apply(moved)
    expected = end @ pose[:3, :3].T + pose[:3, 3]
    np.testing.assert_allclose(deskew_to_world(points, times, rotvec, trans, pose), expected, atol=1e-12)


def _ids(layer: VoxelMap) -> np.ndarray:
    cells = np.flatnonzero(layer.keys[: layer.cells] >= 0)
    return np.concatenate([c * PER_CELL + np.arange(layer.count[c]) for c in cells])


def test_a_neighbourhood_wider_than_four_map_voxels_is_refused():
    with pytest.raises(ValueError, match="at most 4 map voxels"):
        VoxelMap(0.25, 1.5, 20, lines=False, dominance=0.05, max_age=5)


def _with_preroll(samples, first: bool):
    """The first sweep's samples come after a second at standstill (the pre-roll): its first
    tick's readings, a second earlier, at rest."""
    from ladfn_sumo.sensor.imu import ImuSamples

    if not first:
        return samples
    n = len(samples.time)
    before = ImuSamples(samples.time[:n] - 1.0, samples.gyro[:n], samples.accel[:n], np.ones(n, bool),
                        samples.extrinsic)
    return ImuSamples.join([before, samples])


def _turning_drive(imu_mode: str, seed: int = 0, launch: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """Rolling-shutter sweeps of the yard: 5 at rest, then 5 m/s with a yaw rate stepping to
    0.6 rad/s (a sharp turn's onset, which a constant-velocity guess lags by a sweep), and
    the IMU's samples of that motion (200 Hz, the ASM330LHH's noise density, no bias): the
    true and the estimated yaw of each sweep [rad]. ``launch``: the fifth sweep reaches the
    speed at 50 m/s^2 and the accelerometer reads it (an estimator that integrates the
    accelerometer needs the speed's change; without, the speed steps from 0 to 5 m/s)."""
    from ladfn_sumo.sensor.imu import GRAVITY, ImuConfig, ImuSamples

    lidar = Lidar(LidarConfig(), _yard(), np.random.default_rng(seed))
    odometry = LoamOdometry(LoamSettings(imu=imu_mode), lidar.config)
    rng, noise = np.random.default_rng([seed, 3]), np.radians(ImuConfig().gyro_noise_density) * np.sqrt(200.0)
    dt, x, y, yaw, truth, estimate = 0.1, -12.0, -6.0, 0.2, [], []
    pose = planar_pose(x, y, yaw, z=1.8)
    for k in range(20):
        speed, rate = (0.0, 0.0) if k < 5 else (5.0, 0.6)
        tau = dt * np.arange(1, 21) / 20
        yaw += rate * dt
        x, y = x + speed * dt * np.cos(yaw - 0.5 * rate * dt), y + speed * dt * np.sin(yaw - 0.5 * rate * dt)
        surge = 50.0 if launch and k == 4 else 0.0  # [m/s^2]
        x, y = x + 0.5 * surge * dt**2 * np.cos(yaw), y + 0.5 * surge * dt**2 * np.sin(yaw)
        end = planar_pose(x, y, yaw, z=1.8)
        scan = lidar.scan(pose, end)
        gyro = np.column_stack([np.zeros(20), np.zeros(20), np.full(20, rate)]) + rng.normal(0.0, noise, (20, 3))
        accel = np.column_stack([np.full(20, surge), np.full(20, speed * rate), np.full(20, GRAVITY)])
        time, rest = k * dt + tau, np.full(20, speed == 0.0)
        samples = _with_preroll(ImuSamples(time, gyro, accel, rest, np.eye(4)), k == 0)
        estimate.append(odometry.register(scan.points, scan.time, scan.ring, imu=samples))
        truth.append(np.linalg.inv(planar_pose(-12.0, -6.0, 0.2, z=1.8)) @ end)
        pose = end
    angle = lambda poses: np.unwrap([np.arctan2(p[1, 0], p[0, 0]) for p in poses])  # noqa: E731
    return angle(truth), angle(estimate)


def _accelerating_in_an_open_field(imu: str = "graph", wheels: bool = False) -> tuple[float, float]:
    """Ground and nothing else — the OSM sample's empty stretches — at rest for half a second,
    then 2 m/s^2 straight ahead for 1.5 s, the IMU reading it exactly (and, with ``wheels``,
    the rear wheels' ABS sensors at 50 Hz, their speed 1 % high): the true and the estimated
    distance driven."""
    from ladfn_sumo.sensor.body import PlanarMotion
    from ladfn_sumo.sensor.imu import GRAVITY, ImuSamples
    from ladfn_sumo.sensor.wheels import WheelConfig, WheelSpeedSensor

    builder = SceneBuilder()
    builder.add(trimesh.creation.box(extents=(200.0, 200.0, 0.2), transform=_at(0, 0, -0.1)), Label.GROUND)
    lidar = Lidar(LidarConfig(), World(builder.scene(Layout(Polygon(), Polygon()))), np.random.default_rng(0))
    odometry = LoamOdometry(LoamSettings(imu=imu), lidar.config)
    dt, accel_x, pose, start = 0.1, 2.0, planar_pose(0.0, 0.0, 0.0, z=1.8), 0.5
    estimate = np.eye(4)
    sensor = WheelSpeedSensor(WheelConfig(), np.random.default_rng(0), (-1.35, 0.0, -1.8))
    sensor.radius = np.full(2, 0.31 / 1.01)  # every wheel's effective radius 1 % under the nominal: reads 1 % high
    for k in range(20):
        tau = dt * np.arange(1, 21) / 20
        time = k * dt + tau
        moving = np.maximum(time - start, 0.0)
        end = planar_pose(0.5 * accel_x * moving[-1] ** 2, 0.0, 0.0, z=1.8)
        scan = lidar.scan(pose, end)
        accel = np.column_stack([np.where(time > start, accel_x, 0.0), np.zeros(20), np.full(20, GRAVITY)])
        samples = _with_preroll(ImuSamples(time, np.zeros((20, 3)), accel, time <= start, np.eye(4)), k == 0)
        speeds = accel_x * np.maximum(np.array([k, k + 1]) * dt - start, 0.0)  # the start at a tick's edge
        read = sensor.sample(PlanarMotion.between(0.0, 0.0, *speeds, 0.0, dt)) if wheels else None
        estimate = odometry.register(scan.points, scan.time, scan.ring, imu=samples, wheels=read)
        pose = end
    return float(pose[0, 3]), float(estimate[0, 3])


def test_the_graph_weighs_each_direction_by_its_rows_no_floor_needed():
    """Only the ground in range: the rows pin z, roll and pitch only. LIDAR-only the estimate
    stands still while the car drives 2.25 m; the fused graph (``imu: graph``), with no
    degeneracy floor or threshold, lets the preintegrated IMU carry x — with the wheels, to
    their 1 % scale error."""
    truth, stood = _accelerating_in_an_open_field("off")
    assert truth == pytest.approx(2.25)
    assert abs(stood) < 0.05
    _, fused = _accelerating_in_an_open_field()
    assert fused == pytest.approx(truth, abs=0.05)
    _, rolled = _accelerating_in_an_open_field(wheels=True)
    assert rolled == pytest.approx(truth, rel=0.02)


def test_with_the_graph_a_sharp_turns_onset_costs_no_heading():
    """LIDAR-only, the constant-velocity guess lags the onset; with the graph the yaw follows
    the true one to a few hundredths of a degree (the IMU's noise over a sweep is 0.002 deg)."""
    truth, lidar_only = _turning_drive("off", launch=True)
    _, fused = _turning_drive("graph", launch=True)
    error = {name: np.degrees(np.abs(est - truth)).max() for name, est in (("off", lidar_only), ("graph", fused))}
    assert error["graph"] < 0.05 and error["graph"] < error["off"], error


def test_the_wheel_factors_jacobians_are_its_errors_derivatives():
    """The rear axle's velocity factor (pose, velocity, the wheels' scale) against central
    differences on the manifold."""
    import gtsam
    from gtsam.symbol_shorthand import S, V, X

    from ladfn_sumo.odometry.fusion import Fusion, GraphSettings
    from ladfn_sumo.sensor.wheels import WheelSpeeds

    fusion = Fusion(GraphSettings())
    fusion.rate = np.array([0.01, -0.02, 0.3])
    reports = WheelSpeeds(np.array([0.1]), np.array([[7.9, 8.1]]), 1.6, 0.31, (-1.35, 0.0, -1.8))
    factor = fusion._wheel_factor(1, reports)
    values = gtsam.Values()
    pose = gtsam.Pose3(gtsam.Rot3.RzRyRx(0.05, -0.02, 0.7), np.array([3.0, 1.0, 0.2]))
    values.insert(X(1), pose)
    values.insert(V(1), np.array([6.0, 5.5, 0.1]))
    values.insert(S(0), 1.004)
    linear = factor.linearize(values)
    analytic, _ = linear.jacobian()
    sigmas = factor.noiseModel().sigmas()
    numeric = np.zeros((3, 10))
    for i in range(10):
        step = np.zeros(10)
        step[i] = 1e-6
        errors = []
        for sign in (1, -1):
            moved = gtsam.Values()
            moved.insert(X(1), pose.retract(sign * step[:6]))
            moved.insert(V(1), values.atVector(V(1)) + sign * step[6:9])
            moved.insert(S(0), 1.004 + sign * step[9])
            errors.append(factor.unwhitenedError(moved))
        numeric[:, i] = (errors[0] - errors[1]) / 2e-6
    np.testing.assert_allclose(analytic, numeric / sigmas[:, None], rtol=1e-5, atol=1e-6)


def test_the_wheel_factor_holds_a_braking_car_whose_body_dives_as_the_gradient_says():
    """A car braking at 3 m/s^2 on a level road for 3 s, its body pitched nose down by the
    graph's own pitch gradient (its pitch mode settled) and turning at 0.2 rad/s: the LIDAR's
    velocity that makes the rear axle roll along the road at the wheels' speed (no slide) and
    the pitch centre keep its height is the factor's zero (the body also rolled outward by
    the graph's roll gradient), and a LIDAR climbing at 0.2 m/s more (three times the dive's
    own part) is more than 2 sigma off."""
    import math

    import gtsam
    from gtsam.symbol_shorthand import S, V, X
    from scipy.spatial.transform import Rotation

    from ladfn_sumo.odometry.fusion import GRAVITY, Fusion, GraphSettings
    from ladfn_sumo.sensor.wheels import WheelSpeeds

    settings = GraphSettings()
    speed, accel, rate = 8.0, -3.0, 0.2
    dive = math.radians(settings.pitch_gradient) * accel / GRAVITY  # nose up > 0: here < 0
    fusion = Fusion(settings)
    fusion.rate = np.array([0.0, 0.0, rate])  # the LIDAR's axes ~ the car's: a yaw rate
    for tick in range(30, -1, -1):  # 3 s of braking, the body's pitch mode settled at its end
        fusion.clock = 3.1 - 0.1 * tick  # the state's instant: the last report's
        last = speed - accel * (0.05 + 0.1 * tick)  # a report is its period's mean: the speed half a period before
        reports = WheelSpeeds(np.array([fusion.clock - 0.1, fusion.clock]),
                              np.array([[last + 0.3, last + 0.3], [last, last]]), 1.6, 0.31, (-1.35, 0.0, -1.8))
        factor = fusion._wheel_factor(1, reports)
    lean = math.radians(settings.roll_gradient) * speed * rate / GRAVITY  # outward: left side up in a left bend
    tilt = Rotation.from_euler("yx", [-dive, lean]).as_matrix()  # a nose-up pitch is a negative turn about y
    axle = np.array([-1.35, 0.0, -1.8])
    road = np.array([speed, 0.0, 0.0])  # the rear axle's velocity, road axes: along it
    lidar_in_road = road - np.cross([0.0, 0.0, rate], tilt @ axle)  # the LIDAR's, road axes (the yaw's lever)
    values = gtsam.Values()
    values.insert(X(1), gtsam.Pose3(gtsam.Rot3(tilt), np.zeros(3)))
    values.insert(V(1), lidar_in_road)
    values.insert(S(0), 1.0)
    sigmas = factor.noiseModel().sigmas()
    assert np.all(np.abs(factor.unwhitenedError(values) / sigmas) < 0.1)
    climbing = gtsam.Values(values)
    climbing.update(V(1), lidar_in_road + np.array([0.0, 0.0, 0.2]))
    assert abs(factor.unwhitenedError(climbing)[2] / sigmas[2]) > 2.0


def test_in_a_bend_the_wheel_factor_expects_the_rolled_lidars_axes_to_see_the_car_move_a_little_down():
    """A car in a steady left bend at 8 m/s and 0.4 rad/s (0.33 g), its body rolled outward by
    the graph's roll gradient: the point between the axles moves towards the bend's inside at
    the yaw rate times its distance ahead of the rear axle while the LIDAR's up axis leans
    towards the outside, so in the LIDAR's axes the car's level motion has a part down. The
    velocity that keeps the rear axle rolling along the road and the pitch centre at its height
    is the factor's zero; read as level in the LIDAR's axes (the factor before the roll, which
    in a 15 m lane change set a pitch the road turned into 0.1 % height, (g)), it is not."""
    import math

    import gtsam
    from gtsam.symbol_shorthand import S, V, X
    from scipy.spatial.transform import Rotation

    from ladfn_sumo.odometry.fusion import GRAVITY, Fusion, GraphSettings
    from ladfn_sumo.sensor.wheels import WheelSpeeds

    settings = GraphSettings()
    speed, rate = 8.0, 0.4
    lean = math.radians(settings.roll_gradient) * speed * rate / GRAVITY  # left side up in a left bend
    tilt = Rotation.from_euler("x", lean).as_matrix()  # the body in the road's axes
    spin = np.array([0.0, 0.0, rate])  # road axes
    fusion = Fusion(settings)
    fusion.rate = tilt.T @ spin  # the gyro's, the LIDAR's axes
    fusion.clock = 1.0
    reports = WheelSpeeds(np.array([0.9, 1.0]), np.array([[speed, speed], [speed, speed]]), 1.6, 0.31,
                          (-1.35, 0.0, -1.8))
    factor = fusion._wheel_factor(1, reports)
    axle = np.array([-1.35, 0.0, -1.8])  # the rear axle from the LIDAR, the LIDAR's axes
    centre = axle + np.array([settings.pitch_centre_ahead, 0.0, 0.0])
    lidar = np.array([speed, 0.0, 0.0]) - np.cross(spin, tilt @ axle)  # the rear axle rolls along the road
    moved = tilt.T @ (lidar + np.cross(spin, tilt @ centre))  # the pitch centre's velocity, the LIDAR's axes
    assert abs((tilt @ moved)[2]) < 1e-12 and moved[2] < -0.005  # level on the road, down in the LIDAR's axes
    values = gtsam.Values()
    values.insert(X(1), gtsam.Pose3(gtsam.Rot3(tilt), np.zeros(3)))
    values.insert(V(1), lidar)
    values.insert(S(0), 1.0)
    sigmas = factor.noiseModel().sigmas()
    assert np.all(np.abs(factor.unwhitenedError(values) / sigmas) < 0.1), factor.unwhitenedError(values) / sigmas
    level = gtsam.Values(values)  # the LIDAR's velocity with no part down its own up axis at the pitch centre
    level.update(V(1), lidar - tilt @ np.array([0.0, 0.0, moved[2]]))
    assert abs(factor.unwhitenedError(level)[2] / sigmas[2]) > 0.4


def test_the_wheel_factors_body_pitch_follows_a_damped_pitch_mode_after_a_step_of_acceleration():
    """The graph's model of the body's pitch (``Fusion._pitch``) after the acceleration steps
    from 0 to 4 m/s^2: the analytic step response of a damped oscillator at the settings'
    frequency and damping — the overshoot exp(-zeta pi / sqrt(1 - zeta^2)) at the damped
    half-period, the gradient's angle once settled — to a hundredth of the angle."""
    import math

    from ladfn_sumo.odometry.fusion import GRAVITY, Fusion, GraphSettings

    settings = GraphSettings()
    fusion = Fusion(settings)
    fusion.clock = 0.0
    fusion._pitch(0.0)
    omega, zeta = 2.0 * math.pi * settings.pitch_frequency, settings.pitch_damping
    damped = omega * math.sqrt(1.0 - zeta**2)
    final = math.radians(settings.pitch_gradient) * 4.0 / GRAVITY
    for t in np.arange(0.1, 4.01, 0.1):
        fusion.clock = float(t)
        angle = fusion._pitch(4.0)
        exact = final * (1.0 - math.exp(-zeta * omega * t) * (math.cos(damped * t)
                                                              + zeta / math.sqrt(1.0 - zeta**2) * math.sin(damped * t)))
        assert angle == pytest.approx(exact, abs=0.01 * final)
    assert angle == pytest.approx(final, rel=0.01)


def test_the_wheel_factor_reads_a_starting_car_at_its_speed_at_the_state_not_an_edge_behind():
    """The ABS sensor (``WheelSpeedSensor``: its tone ring, its edges, its window) on a car
    pulling away at 4 m/s^2: below about 4 m/s a report is the last edge's period, about that
    period old, not half a report's. At each tick's end the true speed is the factor's zero
    within its sigma and unbiased over the ramp (mean of the whitened errors under 0.3 sigma;
    a reading taken half a report's period old is 3-4 sigma slow at 1.2-1.6 m/s); a reading of
    0 while the car moves (no two edges yet) says nothing about the speed."""
    import gtsam
    from gtsam.symbol_shorthand import S, V, X

    from ladfn_sumo.odometry.fusion import NO_WHEEL_WORD, Fusion, GraphSettings
    from ladfn_sumo.sensor.body import PlanarMotion
    from ladfn_sumo.sensor.wheels import WheelConfig, WheelSpeedSensor

    sensor = WheelSpeedSensor(WheelConfig(radius_error=0.0, wheel_radius_error=0.0), np.random.default_rng(3))
    fusion = Fusion(GraphSettings())
    accel, dt, whitened, starting = 4.0, 0.1, [], []
    for tick in range(20):
        reports = sensor.sample(PlanarMotion.between(0.0, 0.0, accel * tick * dt, accel * (tick + 1) * dt, 0.0, dt))
        fusion.clock = (tick + 1) * dt
        factor = fusion._wheel_factor(1, reports)
        values = gtsam.Values()
        values.insert(X(1), gtsam.Pose3())
        values.insert(V(1), np.array([accel * fusion.clock, 0.0, 0.0]))
        values.insert(S(0), 1.0)
        sigma = factor.noiseModel().sigmas()[0]
        if reports.speed[-1].mean() > 0.0:
            whitened.append(factor.unwhitenedError(values)[0] / sigma)
        else:
            starting.append(sigma)
    whitened = np.array(whitened)
    assert len(whitened) >= 17 and starting and all(s == NO_WHEEL_WORD for s in starting)
    assert np.all(np.abs(whitened) < 3.0)
    assert abs(whitened.mean()) < 0.3


def test_a_start_ramps_accelerometer_scale_error_does_not_become_a_pitch_that_the_road_turns_into_height():
    """The car's IMU (``sensor.imu``: its turn-on biases, noise, bias walk) with its forward
    sensitivity 1 % high, and the ABS wheel speeds, on a level road: 2 s from rest to 8 m/s,
    13 s at that speed, no LIDAR. Relative to the standstill's reference the accelerometer's
    bias is zero at the start, so the ramp's error goes to the wheels' scale (the distance),
    not to a bias a straight road holds as a pitch: the pose's pitch within 0.02 deg and its
    height within 0.05 % of the distance (with the bias at the turn-on class, 0.05 deg and
    0.11 %)."""
    import math

    from ladfn_sumo.odometry.fusion import Fusion, GraphSettings
    from ladfn_sumo.sensor.body import BodyTrack, PlanarMotion
    from ladfn_sumo.sensor.imu import Imu, ImuConfig, ImuSamples
    from ladfn_sumo.sensor.wheels import WheelConfig, WheelSpeedSensor

    imu = Imu(ImuConfig(), np.eye(4), np.random.default_rng(0))
    imu.accel_scale = np.array([1.01, 1.0, 1.0])
    preroll = imu.at_rest(1.0)
    wheels = WheelSpeedSensor(WheelConfig(radius_error=0.0, wheel_radius_error=0.0), np.random.default_rng(1))
    fusion = Fusion(GraphSettings())

    def speed(t):
        return min(4.0 * t, 8.0)

    for tick in range(150):
        motion = PlanarMotion.between(0.0, 0.0, speed(0.1 * tick), speed(0.1 * tick + 0.1), 0.0, 0.1)
        samples = imu.sample(0.1 * tick, motion, BodyTrack.still(0.1 * np.arange(1, 21) / 20))
        reports = wheels.sample(motion)
        if tick == 0:
            fusion.start(ImuSamples.join([preroll, samples]), reports)
        else:
            fusion.predict(samples)
            pose = fusion.update(None, None, None, reports)
    distance = pose[0, 3]
    assert distance > 100.0
    assert abs(math.degrees(math.asin(-pose[2, 0]))) < 0.02
    assert abs(pose[2, 3]) < 0.0005 * distance


def _corridor_rows(shift: np.ndarray):
    """Point-to-plane rows of a corridor — two walls along x (normal y) and the ground
    (normal z), hundreds of rows each — and one row facing x: the features lie ``shift``
    off their planes."""
    rng = np.random.default_rng(5)
    walls = np.c_[rng.uniform(-20, 20, 400), np.repeat([5.0, -5.0], 200), rng.uniform(0, 5, 400)]
    ground = np.c_[rng.uniform(-20, 20, 300), rng.uniform(-5, 5, 300), np.zeros(300)]
    foot = np.r_[walls, ground, [[10.0, 0.0, 1.0]]]
    normal = np.r_[np.tile([0.0, 1.0, 0.0], (400, 1)), np.tile([0.0, 0.0, 1.0], (300, 1)), [[1.0, 0.0, 0.0]]]
    return foot + shift, foot, normal, np.zeros(len(foot), dtype=np.int64)


def test_a_prior_holds_the_direction_no_row_pins_and_leaves_the_rest_to_the_rows():
    """The corridor without its one row facing x: nothing pins x. With a prior on the
    translation (its mean 0.3 m along x; 1e4 /m^2 along x, 1 /m^2 across — against hundreds
    of rows) x goes to the prior's mean and y and z where the walls and the ground put them; a
    zero prior is ``solve_pairs`` to the last bit."""
    from ladfn_sumo.odometry.registration import solve_pairs, solve_pairs_with_prior

    shift = np.array([0.2, 0.1, 0.05])
    src, foot, normal, group = (a[:-1] for a in _corridor_rows(shift))
    mean = np.eye(4)
    mean[:3, 3] = (0.3, 0.0, 0.0)
    prior = np.zeros((6, 6))
    prior[3:, 3:] = np.diag([1e4, 1.0, 1.0])
    args = (src, foot, normal, group, np.eye(4), np.eye(4), 1.0, 20, 1e-10)
    _, end = solve_pairs_with_prior(*args, prior, mean)
    assert end[0, 3] == pytest.approx(0.3, abs=1e-6)
    np.testing.assert_allclose(end[1:3, 3], -shift[1:], atol=2e-3)
    _, plain = solve_pairs(*args)
    _, zero = solve_pairs_with_prior(*args, np.zeros((6, 6)), mean)
    assert np.array_equal(plain, zero)
    assert plain[0, 3] == 0.0  # without a prior x keeps its guess: nothing moves it


def test_the_graphs_factor_of_the_rows_is_their_cost_linearised_wherever_it_was_solved():
    """The rows' factor (``fusion.rows_factor``) built at two different poses from the same
    quadratic cost (the information pinning y and yaw only, the gradient what the cost has
    there) gives the same error about them (to first order: GTSAM's tangent couples a turn
    with the translation): its mean is the rows' own, not the pose it was handed; beside a
    prior it moves only the directions the rows pin; and it sees the pose relative to the
    first state's (the odometry frame), whatever the two's place in the level frame."""
    import gtsam
    from gtsam.symbol_shorthand import X

    from ladfn_sumo.odometry.fusion import rows_factor

    information = np.zeros((6, 6))
    information[2, 2], information[4, 4] = 400.0, 2500.0  # yaw, y
    minimum = np.r_[0.0, 0.0, 0.01, 0.0, -0.2, 0.0]  # where the rows put the pose: yaw 0.01, y -0.2

    def at(x: float, y: float, yaw: float):
        pose = gtsam.Pose3(gtsam.Rot3.Rz(yaw), np.array([x, y, 0.0]))
        offset = np.r_[0.0, 0.0, yaw, x, y, 0.0] - minimum
        return pose, information @ offset  # small angles: the tangent about the sensor, world axes

    factors = [rows_factor(X(0), X(1), at(*where)[0].matrix(), information, at(*where)[1])
               for where in ((0.0, 0.0, 0.0), (0.05, -0.18, 0.008))]
    level = gtsam.Pose3(gtsam.Rot3.Ypr(0.0, 0.02, -0.03), np.zeros(3))  # the first state tilted in the level frame
    for probe in ((0.02, -0.19, 0.009), (-0.03, -0.22, 0.012), (0.0, -0.2, 0.01)):
        values, tilted = gtsam.Values(), gtsam.Values()
        values.insert(X(0), gtsam.Pose3())
        values.insert(X(1), at(*probe)[0])
        tilted.insert(X(0), level)
        tilted.insert(X(1), level.compose(at(*probe)[0]))
        errors = [f.error(values) for f in factors]
        assert errors[0] == pytest.approx(errors[1], rel=0.03, abs=1e-3)  # of 50 at the one
        assert errors[0] == pytest.approx(0.5 * at(*probe)[1] @ np.linalg.pinv(information) @ at(*probe)[1],
                                          rel=0.03, abs=1e-3)  # the cost itself
        assert factors[0].error(tilted) == pytest.approx(errors[0], rel=1e-9)
    graph = gtsam.NonlinearFactorGraph()
    graph.add(factors[1])
    graph.add(gtsam.PriorFactorPose3(X(0), level, gtsam.noiseModel.Isotropic.Sigma(6, 1e-6)))
    graph.add(gtsam.PriorFactorPose3(X(1), level.compose(gtsam.Pose3(gtsam.Rot3(), np.array([3.0, 0.0, 0.0]))),
                                     gtsam.noiseModel.Isotropic.Sigma(6, 1.0)))
    start = gtsam.Values()
    start.insert(X(0), level)
    start.insert(X(1), level)
    solved = gtsam.LevenbergMarquardtOptimizer(graph, start).optimize()
    relative = solved.atPose3(X(0)).between(solved.atPose3(X(1)))
    assert relative.x() == pytest.approx(3.0, abs=1e-3)  # along x the prior's word: no row pins it
    assert relative.y() == pytest.approx(-0.2 * 2500.0 / 2501.0, abs=1e-3)  # y: the rows' (2500 against 1)
    assert relative.rotation().yaw() == pytest.approx(0.01 * 400.0 / 401.0, abs=1e-4)


def test_the_graphs_own_factors_jacobians_are_their_errors_derivatives():
    """The rows' factor and the standstill's (hand-written CustomFactors) linearise as their
    errors change under a small step of each variable (central differences on GTSAM's own
    retraction), the rows' about a pose a sweep's correction from their solution (their
    Jacobian leaves out the rotation's second-order terms): a wrong sign or axis there would
    pull the graph the wrong way only slowly."""
    import gtsam
    from gtsam.symbol_shorthand import B, X

    from ladfn_sumo.odometry.fusion import _standstill_factor, rows_factor

    rng = np.random.default_rng(5)
    information = rng.normal(size=(6, 6))
    information = information @ information.T + np.eye(6)
    registered = gtsam.Pose3(gtsam.Rot3.Ypr(0.3, 0.01, -0.02), np.array([4.0, -1.0, 0.1])).matrix()
    extrinsic = gtsam.Rot3.Ypr(0.05, -0.02, 0.03).matrix()
    factors = [rows_factor(X(0), X(1), registered, information, rng.normal(size=6)),
               _standstill_factor(X(0), B(0), np.array([0.1, -0.2, 9.8]), extrinsic, 0.01)]
    values = gtsam.Values()
    values.insert(X(0), gtsam.Pose3(gtsam.Rot3.Ypr(0.0, 0.02, -0.01), np.array([0.01, 0.0, 0.0])))
    near = gtsam.Pose3(gtsam.Rot3.Ypr(0.004, -0.003, 0.002), np.array([0.02, -0.01, 0.01]))  # about a sweep's
    values.insert(X(1), values.atPose3(X(0)).compose(gtsam.Pose3(registered)).compose(near))
    values.insert(B(0), gtsam.imuBias.ConstantBias(np.array([0.05, -0.03, 0.01]), np.zeros(3)))
    for factor in factors:
        linear = factor.linearize(values)
        jacobian, _ = linear.jacobian()
        columns = []
        for key in factor.keys():
            for axis in range(6):  # a pose's tangent and a bias's (accelerometer, gyro) are both six
                step = np.zeros(6)
                step[axis] = 1e-6
                ends = []
                for sign in (1.0, -1.0):
                    moved = gtsam.Values(values)
                    if key == B(0):
                        moved.update(key, values.atConstantBias(key).retract(sign * step))
                    else:
                        moved.update(key, values.atPose3(key).retract(sign * step))
                    ends.append(factor.unwhitenedError(moved))
                columns.append((ends[0] - ends[1]) / 2e-6)
        whitened = factor.noiseModel().Whiten(np.column_stack(columns))
        assert jacobian == pytest.approx(whitened, abs=2e-3 * np.abs(whitened).max())


def test_each_layers_rows_are_weighted_by_their_own_spread_and_a_handful_by_none():
    """the fused loam's registration factor (``layered_information``): the ground's 2000 rows fit to
    1 cm pin the height, a layer of 200 facets fit to 5 cm the lateral, 6 rows the forward. The
    lateral's information is the facets' count over their own variance (5 cm: 200 / 0.05^2 =
    8e4 per m^2), not over the rows' pooled one (about 1.8 cm, which made it eight times as sure);
    the forward's, from six rows, none."""
    from ladfn_sumo.odometry.loam import layered_information

    rng = np.random.default_rng(3)

    def layer(n, normal, sigma, group):
        src = rng.uniform(-20.0, 20.0, (n, 3))
        normals = np.tile(np.asarray(normal, dtype=float), (n, 1))
        foot = src - rng.normal(0.0, sigma, n)[:, None] * normals
        return src, foot, normals, np.full(n, group, dtype=np.int64)

    layers = [layer(2000, (0, 0, 1), 0.01, 3), layer(200, (0, 1, 0), 0.05, 2), layer(6, (1, 0, 0), 0.01, 2)]
    matrix, _, pooled = layered_information(layers, np.zeros(3), 0.5, 0.01)
    assert matrix[5, 5] == pytest.approx(2000 / 0.01**2, rel=0.1)
    assert matrix[4, 4] == pytest.approx(200 / 0.05**2, rel=0.2)
    assert matrix[3, 3] == 0.0
    assert 200 / pooled > 4 * matrix[4, 4]  # the pooled variance would have made the facets far surer


def test_the_pitch_modes_closed_form_exponential_is_scipys():
    """The wheel factor's body pitch steps its mode by exp(A t) in closed form (``fusion._expm2``):
    scipy's Pade ``expm`` to rounding, under-, critically and over-damped, from 0 to 10 s."""
    from scipy.linalg import expm

    from ladfn_sumo.odometry.fusion import _expm2

    omega = 2 * np.pi * 1.3
    for damping in (0.3, 1.0, 2.0):
        for span in (0.0, 0.01, 0.1, 1.0, 10.0):
            a = np.array([[0.0, 1.0], [-omega**2, -2.0 * damping * omega]]) * span
            assert np.allclose(_expm2(a), expm(a), rtol=1e-12, atol=1e-14)


def test_the_graphs_prediction_moves_the_imus_reading_to_the_lidar_across_an_angular_acceleration():
    """The body rolls up about the LIDAR's own point (which stays still) at 2.8 rad/s^2, as a
    car's body into a sharp lane change, the IMU 1.3 m below it reading the arm's tangential
    and centripetal accelerations and gravity: the graph's prediction over the 0.1 s keeps the
    LIDAR where it stood and turns it by the roll. GTSAM's own lever-arm correction has the
    centripetal term alone (``Fusion.predict``): without the tangential one the same samples
    move the LIDAR 18 mm sideways."""
    import gtsam

    from ladfn_sumo.odometry.fusion import GRAVITY, Fusion, GraphSettings
    from ladfn_sumo.sensor.imu import ImuSamples

    rate, alpha = 200.0, 2.8
    arm = np.array([0.0, 0.0, -1.3])
    extrinsic = np.eye(4)
    extrinsic[:3, 3] = arm
    standing = np.arange(-199, 1) / rate
    fusion = Fusion(GraphSettings())
    fusion.start(ImuSamples(standing, np.zeros((200, 3)), np.tile([0.0, 0.0, GRAVITY], (200, 1)),
                            np.ones(200, dtype=bool), extrinsic), None)
    times = np.arange(1, 21) / rate
    gyro, accel = [], []
    for t in times:
        spin, turn = np.array([alpha * t, 0.0, 0.0]), gtsam.Rot3.Rx(0.5 * alpha * t * t).matrix()
        gyro.append(spin)
        accel.append(np.cross([alpha, 0.0, 0.0], arm) + np.cross(spin, np.cross(spin, arm)) + turn.T @ [0, 0, GRAVITY])
    predicted = fusion.predict(ImuSamples(times, np.array(gyro), np.array(accel), np.zeros(20, dtype=bool),
                                          extrinsic))
    assert np.linalg.norm(predicted[:3, 3]) < 1e-3  # [m] (18 mm without the tangential term)
    roll = gtsam.Rot3(predicted[:3, :3]).roll()
    assert roll == pytest.approx(np.sum(gyro, axis=0)[0] / rate, rel=1e-6)  # each sample's rate over its interval
