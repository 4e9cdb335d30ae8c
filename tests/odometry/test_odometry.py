"""LIDAR odometry on real sweeps from the simulator, LOAM features, "+F", y_c."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import ROOT, routes, straight_network, write_sumocfg

from ladfn_sumo.cosim import CoSimulation
from ladfn_sumo.experiments.calibration import OpenLoopRun, drive_open_loop
from ladfn_sumo.geometry import transform_points
from ladfn_sumo.metrics import drift_metrics
from ladfn_sumo.odometry import features
from ladfn_sumo.odometry.base import OdometryConfig
from ladfn_sumo.odometry.filtering import drop_vehicles
from ladfn_sumo.simulation.scenario import load_scenario
from ladfn_sumo.simulation.scripted import ScriptedEgo
from ladfn_sumo.world.labels import Label
from ladfn_sumo.world.static import WorldConfig

CALIBRATION = ROOT / "scenarios" / "calibration"


def _rich_run(lateral: float):
    return drive_open_loop(CALIBRATION / "rich.sumocfg", OdometryConfig(), lateral=lateral, distance=60.0, seed=0)


@pytest.fixture(scope="module")
def lane_centre_run():
    """60 m of the calibration's rich stretch at the lane centre (shared by two tests)."""
    return _rich_run(0.0)


def test_default_backend_stays_within_the_calibration_bound_on_a_static_straight_run(lane_centre_run):
    metrics = drift_metrics(lane_centre_run.gt, lane_centre_run.est)
    assert metrics.distance_m == pytest.approx(60.0, abs=1.0)
    assert 100 * metrics.final_drift_m / metrics.distance_m <= 1.0
    assert metrics.yaw_offset_deg < 1.0


def test_hugging_the_feature_side_drifts_less_than_the_lane_centre(lane_centre_run):
    """The paper's premise on the calibration's rich stretch (facades 18-20 m away): 3.5 m
    closer to them, the same static run drifts about half as much (docs/odometry.md, calibration)."""
    hugging = _rich_run(3.5)
    centre = drift_metrics(lane_centre_run.gt, lane_centre_run.est).avg_drift_m
    assert drift_metrics(hugging.gt, hugging.est).avg_drift_m < 0.75 * centre


def _sweeps(cfg, ticks: int = 6, world: WorldConfig | None = None, lateral: float | None = None):
    scenario = load_scenario(cfg)
    with CoSimulation(scenario, seed=3, world=world) as sim:
        box = sim.start()
        s0, y = sim.frame.to_frenet(np.array([[box.x, box.y]]))[0]
        ego = ScriptedEgo(sim.frame, s0, y if lateral is None else lateral, 8.0)
        out = []
        for k in range(1, ticks + 1):
            tick = sim.tick(ego.pose(0.1 * k))
            out.append((tick, sim.sensor_pose(sim.ego_pose)))
        return sim, out


def _plain_building_scene(tmp_path, side: float = 1.0):
    straight_network(tmp_path, length=120.0)
    routes(tmp_path, "")
    y0, y1 = sorted((side * 10.0, side * 22.0))
    (tmp_path / "p.poly.xml").write_text(
        f'<additional><poly id="b" type="building" shape="30,{y0} 70,{y0} 70,{y1} 30,{y1}">'
        '<param key="height" value="12"/></poly>'
        f'<poi id="pole" type="lamp" x="26" y="{-side * 7.0}"/></additional>')
    return write_sumocfg(tmp_path, "n.net.xml", "r.rou.xml", "p.poly.xml")


def test_sharp_edges_land_on_corners_and_poles_not_on_walls_or_ground(tmp_path):
    """Per point, the chance of being picked as a sharp edge: high at the building's
    corners and on the pole (where at most 2 of its few points a ring can be picked),
    lower on the flat walls, far lower on the ground. (LOAM's unnormalised curvature of a
    flat wall exceeds 0.1 in ~13 % of points under 2 cm range noise, so a sector with nothing better picks some of them:
    true of A-LOAM on real VLP-16 data too.)"""
    cfg = _plain_building_scene(tmp_path)
    _, sweeps = _sweeps(cfg, world=WorldConfig(facade_detail=False, dressing="never"))
    corners = np.array([(30, 10), (70, 10), (70, 22), (30, 22)], dtype=float)
    picked = {name: [0, 0] for name in ("corner", "pole", "wall", "ground")}
    for tick, sensor in sweeps:
        scan = tick.scan
        sharp = np.zeros(len(scan), dtype=bool)
        sharp[features.extract(scan.points, scan.ring).sharp] = True
        xy = transform_points(sensor, scan.points)[:, :2]
        to_corner = np.min(np.linalg.norm(xy[:, None] - corners[None], axis=2), axis=1)
        building = scan.label == Label.BUILDING
        groups = {
            "corner": building & (to_corner < 0.3),
            "pole": scan.label == Label.POLE,
            "wall": building & (to_corner > 1.0),
            "ground": np.isin(scan.label, [Label.GROUND, Label.ROAD, Label.SIDEWALK]),
        }
        for name, members in groups.items():
            picked[name][0] += int(np.sum(sharp & members))
            picked[name][1] += int(np.sum(members))
    rate = {name: hits / max(count, 1) for name, (hits, count) in picked.items()}
    assert picked["corner"][1] > 50 and picked["pole"][1] > 50
    assert rate["corner"] > 3 * rate["wall"] and rate["pole"] > 1.5 * rate["wall"]
    assert rate["corner"] > 10 * rate["ground"] and rate["pole"] > 10 * rate["ground"]


def _yc(sim, sweeps) -> float:
    values = []
    for tick, sensor in sweeps:
        scan = tick.scan
        edges = features.extract(scan.points, scan.ring).less_sharp
        world = transform_points(sensor, scan.points[edges])
        lateral = sim.frame.to_frenet(world[:, :2])[:, 1]
        values.append(features.feature_centroid(lateral, scale=10.0))
    return float(np.mean(values))


def test_yc_flips_sign_when_the_buildings_switch_side(tmp_path):
    left, right = tmp_path / "left", tmp_path / "right"
    left.mkdir(), right.mkdir()
    yc_left = _yc(*_sweeps(_plain_building_scene(left, +1.0), ticks=3, world=WorldConfig(dressing="never")))
    yc_right = _yc(*_sweeps(_plain_building_scene(right, -1.0), ticks=3, world=WorldConfig(dressing="never")))
    assert yc_left > 0.15 and yc_right < -0.15


def test_filter_removes_every_vehicle_point_and_nothing_else(tiny_scene):
    _, sweeps = _sweeps(tiny_scene, ticks=3)
    scan = sweeps[-1][0].scan
    filtered = drop_vehicles(scan)
    vehicle = scan.label == Label.VEHICLE
    assert vehicle.sum() > 100
    assert not np.any(filtered.label == Label.VEHICLE)
    np.testing.assert_array_equal(filtered.points, scan.points[~vehicle])
    np.testing.assert_array_equal(filtered.time, scan.time[~vehicle])
    np.testing.assert_array_equal(filtered.ring, scan.ring[~vehicle])


def test_curvature_is_the_a_loam_sum():
    rng = np.random.default_rng(0)
    ring = rng.normal(size=(40, 3))
    c = features.curvature(ring)
    i = 17
    expected = np.sum(ring[i - 5: i + 6], axis=0) - 11 * ring[i]
    assert c[i] == pytest.approx(float(expected @ expected))
    assert np.isnan(c[:5]).all() and np.isnan(c[-5:]).all()


def test_feature_centroid_is_clipped_and_scaled():
    assert features.feature_centroid(np.array([4.0, 6.0]), 10.0) == pytest.approx(0.5)
    assert features.feature_centroid(np.array([-40.0]), 10.0) == -1.0
    assert features.feature_centroid(np.array([]), 10.0) == 0.0


def test_the_start_ramps_error_is_read_at_the_ramps_end_and_is_nothing_without_a_ramp():
    n = 30
    gt = np.repeat(np.eye(4)[None], n, axis=0)
    gt[:, 0, 3] = np.arange(n) * 0.8
    est = gt.copy()
    est[:, 1, 3] = np.arange(n) * 0.01  # a lateral error growing 1 cm a sweep
    ramp = OpenLoopRun(gt, est, np.full(n, 0.01), ramp_sweeps=20).summary()["ramp_error_m"]
    assert ramp == pytest.approx(0.19)  # the 20th sweep, the ramp's end
    assert OpenLoopRun(gt, est, np.full(n, 0.01), ramp_sweeps=0).summary()["ramp_error_m"] == 0.0  # not the last


def test_a_motions_nees_is_its_error_over_its_own_covariance_and_the_share_inside_reads_the_chi_square_bound():
    from scipy.spatial.transform import Rotation

    from ladfn_sumo.experiments.calibration import increment_nees

    gt = np.repeat(np.eye(4)[None], 2, axis=0)
    gt[1, :3, :3] = Rotation.from_euler("z", 0.3).as_matrix()  # a turn and a step: the motion's own axes matter
    gt[1, :3, 3] = (1.0, 0.2, 0.0)
    error = np.eye(4)
    error[:3, 3] = (0.1, 0.0, -0.05)  # in the motion's axes at its end: 10 cm forward and 5 cm down too far
    est = np.stack([gt[0], gt[1] @ np.linalg.inv(error)])
    sigmas = np.array([0.01, 0.01, 0.01, 0.1, 0.2, 0.05])  # rotation [rad], translation [m]
    assert increment_nees(gt, est, np.diag(sigmas**2)) == pytest.approx(1.0**2 + 1.0**2, rel=1e-6)
    run = OpenLoopRun(gt, est, np.zeros(2), 0, nees=np.array([np.nan, 1.0, 12.0, 13.0, 2.0]))
    assert run.summary()["nees_inside_pct"] == 75.0  # 12.59 is chi-square's 95 % bound for 6: 1, 12, 2 inside of 4


def test_on_a_bare_bend_the_graph_tells_the_accelerometers_bias_from_a_tilt_and_keeps_the_height():
    """The calibration's bare bend (k): 50 m straight, then 90 deg left at 60 m radius, only
    road and kerbs. At standstill a horizontal accelerometer bias and a tilt read the same; a
    graph that takes the reading as level (the first state's tilt pinned) holds the bias as a
    tilt, which the bend turns under the car, and the ground map turns that into height. With
    the tilt an unknown beside the bias, tied by the standstill, the bend tells them apart:
    on the same sweeps the height stays within the estimator issue's 0.1 % of the run."""
    from ladfn_sumo.experiments.calibration import record_open_loop, replay
    from ladfn_sumo.odometry.names import estimator_settings
    from ladfn_sumo.sensor.body import BodyConfig
    from ladfn_sumo.sensor.imu import ImuConfig
    from ladfn_sumo.sensor.wheels import WheelConfig

    recording = record_open_loop(CALIBRATION / "bare_bend.sumocfg", lateral=0.0, seed=1, body=BodyConfig(),
                                 imu=ImuConfig(), wheels=WheelConfig(), world=WorldConfig(dressing="never"))
    level = replay(recording, OdometryConfig(**estimator_settings("loam"))).summary()
    pinned = replay(recording, OdometryConfig(**estimator_settings("loam", loam={"graph": {"tilt_prior": 1e-4}})))
    assert level["z_pct"] < 0.05
    assert pinned.summary()["z_pct"] > 0.1  # the mechanism: the same sweeps with the tilt taken as level
