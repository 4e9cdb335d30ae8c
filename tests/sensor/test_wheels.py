"""The wheel-speed sensors against analytic motion: a constant speed reads the speed scaled
by the nominal over the true radius, a constant turn the yaw rate times the track between
the wheels, braking its slip; nothing below the floor; the reports at the stated rate,
continuous across ticks."""

from __future__ import annotations

import numpy as np
import pytest
from pydantic import ValidationError

from ladfn_sumo.sensor.body import GRAVITY, PlanarMotion
from ladfn_sumo.sensor.wheels import WheelConfig, WheelSpeedSensor

DT = 0.1


def _drive(sensor: WheelSpeedSensor, motions) -> tuple[np.ndarray, np.ndarray]:
    reports = [sensor.sample(m) for m in motions]
    return np.concatenate([r.time for r in reports]), np.vstack([r.speed for r in reports])


def test_a_constant_speed_reads_the_speed_over_the_radius_error_at_the_stated_rate():
    sensor = WheelSpeedSensor(WheelConfig(), np.random.default_rng(7))
    times, speed = _drive(sensor, [PlanarMotion(0.0, 8.0, 0.0, 0.0, 0.0, DT)] * 30)
    np.testing.assert_allclose(np.diff(times), 1.0 / 50.0, atol=1e-9)  # 50 Hz, across ticks
    assert len(times) == 150 and times[-1] == pytest.approx(3.0)
    expected = 8.0 * WheelConfig().radius / sensor.radius  # the car knows the nominal radius only
    np.testing.assert_allclose(speed[5:].mean(axis=0), expected, rtol=5e-4)
    assert abs(sensor.radius / WheelConfig().radius - 1.0).max() < 0.03  # a drawn error of the stated size
    assert speed[5:].std(axis=0).max() < 0.05  # a few teeth a window, each off by its pitch error


def test_in_a_turn_the_outer_wheel_reads_faster_by_the_yaw_rate_times_the_track():
    config = WheelConfig(radius_error=0.0, wheel_radius_error=0.0, tooth_error=0.0)
    sensor = WheelSpeedSensor(config, np.random.default_rng(0))
    curvature = 0.05  # [1/m] at 8 m/s: 0.4 rad/s to the left
    _, speed = _drive(sensor, [PlanarMotion(0.0, 8.0, 0.0, 0.0, curvature, DT)] * 20)
    left, right = speed[5:].mean(axis=0)
    assert right - left == pytest.approx(8.0 * curvature * config.track, rel=0.01)
    assert 0.5 * (left + right) == pytest.approx(8.0, rel=1e-3)


def test_a_braked_wheel_turns_slower_by_its_slip_and_nothing_below_the_floor_reads():
    config = WheelConfig(radius_error=0.0, wheel_radius_error=0.0, tooth_error=0.0)
    sensor = WheelSpeedSensor(config, np.random.default_rng(0))
    decel = 3.0
    motions = [PlanarMotion(0.0, 9.0 - decel * DT * k, -decel, 0.0, 0.0, DT) for k in range(20)]
    times, speed = _drive(sensor, motions)
    slip = config.rear_brake_share * decel / (config.slip_stiffness * config.rear_load_share * GRAVITY)
    window = 1.0 / config.rate  # a report is the mean over its window: the true speed at the window's middle
    truth = 9.0 - decel * (times - 0.5 * window)
    ratio = speed[5:, 0] / truth[5:]  # each report within its few edges' timing, their mean the slip's
    np.testing.assert_allclose(ratio[truth[5:] > 5.0], 1.0 - slip, rtol=5e-3)  # 4 or more edges a window
    assert ratio.mean() == pytest.approx(1.0 - slip, rel=1e-3)
    assert 0.01 < slip < 0.03  # a firm stop's slip: one or two per cent

    slow = WheelSpeedSensor(config, np.random.default_rng(0))
    _, crawl = _drive(slow, [PlanarMotion(0.0, 0.5, 0.0, 0.0, 0.0, DT)] * 30)
    assert crawl[-10:].mean() == pytest.approx(0.5, rel=0.05)  # fewer than two edges a window: the period
    _, creep = _drive(slow, [PlanarMotion(0.0, 0.2, 0.0, 0.0, 0.0, DT)] * 30)
    assert not creep[-20:].any()  # below the passive sensor's floor


def test_the_same_seed_reads_the_same_and_a_bad_setting_is_refused():
    motions = [PlanarMotion(0.0, 6.0, 0.5, 0.01, 0.02, DT)] * 10
    a = _drive(WheelSpeedSensor(WheelConfig(), np.random.default_rng(3)), motions)[1]
    b = _drive(WheelSpeedSensor(WheelConfig(), np.random.default_rng(3)), motions)[1]
    c = _drive(WheelSpeedSensor(WheelConfig(), np.random.default_rng(4)), motions)[1]
    assert np.array_equal(a, b) and not np.array_equal(a, c)
    for bad in ({"rate": 0.0}, {"teeth": 2}, {"rear_brake_share": 1.5}, {"radius_error": -0.1}):
        with pytest.raises(ValidationError):
            WheelConfig(**bad)
    assert np.isfinite(a).all()


def test_the_wheel_speeds_change_nothing_the_car_does_but_through_the_graph_that_reads_them(tiny_scene, tmp_path):
    """Their own random stream: with an estimator that does not read them (the paper's
    LIDAR-only loam) a run with them off is the same run; the default graph takes them."""
    from ladfn_sumo.run import main as run_main

    off = tmp_path / "off.yaml"
    off.write_text("wheels:\n  enabled: false\n")
    for estimator in ("loam-lidar", "loam"):
        run_main([str(tiny_scene), "--out", str(tmp_path / f"on_{estimator}"), "--quiet", "--odometry", estimator])
        run_main([str(tiny_scene), "--out", str(tmp_path / f"off_{estimator}"), "--quiet", "--odometry", estimator,
                  "--config", str(off)])
    assert (tmp_path / "on_loam" / "est.tum").read_bytes() != (tmp_path / "off_loam" / "est.tum").read_bytes()
    on, off = tmp_path / "on_loam-lidar", tmp_path / "off_loam-lidar"
    for name in ("gt.tum", "est.tum", "trace.csv"):
        assert (on / name).read_bytes() == (off / name).read_bytes(), name
