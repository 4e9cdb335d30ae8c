"""Spline against scipy, trackable waypoints, Stanley convergence on a line and on a curve, the bicycle."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.interpolate import CubicSpline

from ladfn_sumo.control.spline import ArcSpline, trackable_waypoints
from ladfn_sumo.control.stanley import StanleyConfig, StanleyController
from ladfn_sumo.control.vehicle import BicycleState, SpeedConfig, bicycle_step, speed_command


def test_spline_agrees_with_scipy_and_a_circle():
    t = np.linspace(0, math.pi / 2, 12)
    points = np.column_stack([50 * np.sin(t), 50 - 50 * np.cos(t)])
    spline = ArcSpline(points)
    chord = np.r_[0, np.cumsum(np.linalg.norm(np.diff(points, axis=0), axis=1))]
    reference = CubicSpline(chord, points[:, 0], bc_type="natural")
    s = np.linspace(0, spline.length, 50)
    np.testing.assert_allclose(spline.position(s)[:, 0], reference(s), atol=1e-9)
    np.testing.assert_allclose(spline.position(chord), points, atol=1e-9)
    middle = s[10:40]
    assert spline.length == pytest.approx(50 * math.pi / 2, rel=2e-3)
    np.testing.assert_allclose(spline.curvature(middle), 1 / 50, rtol=0.05)
    heading = spline.yaw(middle)
    arc_angle = np.arcsin(np.clip(spline.position(middle)[:, 0] / 50, -1, 1))
    np.testing.assert_allclose(heading, arc_angle, atol=0.01)


def test_trackable_waypoints_remove_the_zigzag_and_keep_the_intent():
    # A plan the shipped policy made beside traffic in scene 2: right by 2 m, zig-zagging.
    plan = np.array([[0, 0], [3, 2], [5, 0], [8, 1], [10, -1], [13, 0], [15, -2], [18, -1], [21, -2], [24, -2],
                     [27, -2]], dtype=float)
    path = trackable_waypoints(plan, smoothing=10.0, max_slope=0.2)
    np.testing.assert_array_equal(path[:, 0], plan[:, 0])
    assert path[0, 1] == 0.0
    slopes = np.diff(path[:, 1]) / np.diff(path[:, 0])
    assert np.all(np.abs(slopes) <= 0.2 + 1e-12)
    assert np.sum(np.diff(np.sign(np.diff(path[:, 1]))) != 0) <= 1  # at most one change of direction
    assert path[-1, 1] == pytest.approx(-2.0, abs=0.15)
    # smoothing 0 keeps the plan where it is followable, and only rate-limits the rest
    straight = np.column_stack([np.arange(0.0, 30.0, 3.0), np.full(10, 1.5)])
    np.testing.assert_allclose(trackable_waypoints(straight, 0.0, 0.2), straight)
    ramp = trackable_waypoints(np.array([[0.0, 0.0], [5.0, 2.0], [10.0, 2.0]]), 0.0, 0.2)
    np.testing.assert_allclose(ramp[:, 1], [0.0, 1.0, 2.0])


def _drive(path: ArcSpline, start: BicycleState, seconds: float, speed: float = 8.0) -> list[float]:
    config = StanleyConfig()
    stanley = StanleyController(config)
    state, errors = start, []
    for _ in range(int(seconds / 0.1)):
        steer = stanley.steer(state.x, state.y, state.yaw, state.speed, path)
        state = bicycle_step(state, steer, speed_command(SpeedConfig(), state.speed, speed), 0.1, config.wheelbase)
        s = np.linspace(0, path.length, 4000)
        errors.append(float(np.min(np.linalg.norm(path.position(s) - (state.x, state.y), axis=1))))
    return errors


def test_stanley_converges_on_a_straight_line():
    path = ArcSpline(np.column_stack([np.linspace(0, 300, 31), np.zeros(31)]))
    errors = _drive(path, BicycleState(0.0, 2.0, 0.3, 5.0), 20.0)
    assert errors[0] > 1.5
    assert max(errors[-50:]) < 0.05


def test_stanley_converges_on_a_curve():
    t = np.linspace(0, math.pi, 60)
    path = ArcSpline(np.column_stack([60 * np.sin(t), 60 - 60 * np.cos(t)]))
    errors = _drive(path, BicycleState(0.0, -1.5, 0.0, 6.0), 18.0, speed=6.0)
    assert max(errors[-60:]) < 0.15


def test_bicycle_goes_straight_and_turns_left_for_positive_steer():
    state = BicycleState(0.0, 0.0, 0.0, 10.0)
    straight = bicycle_step(state, 0.0, 0.0, 0.1, 2.7)
    assert (straight.x, straight.y, straight.yaw) == pytest.approx((1.0, 0.0, 0.0))
    left = bicycle_step(state, 0.2, 0.0, 0.1, 2.7)
    assert left.y > 0 and left.yaw > 0
    assert speed_command(SpeedConfig(), 0.0, 100.0) == SpeedConfig().max_accel


def test_the_wheels_turn_at_most_at_the_steering_rate():
    state = BicycleState(0.0, 0.0, 0.0, 8.0)
    angles = []
    for _ in range(5):
        state = bicycle_step(state, 0.2, 0.0, 0.1, 2.7, steer_rate=0.35)
        angles.append(state.steer)
    assert angles == pytest.approx([0.035, 0.07, 0.105, 0.14, 0.175])
    # the yaw rate follows the wheels: the first step turns as a 0.035 rad command would, unlimited
    first = bicycle_step(BicycleState(0.0, 0.0, 0.0, 8.0), 0.2, 0.0, 0.1, 2.7, steer_rate=0.35)
    assert first.yaw == pytest.approx(bicycle_step(BicycleState(0.0, 0.0, 0.0, 8.0), 0.035, 0.0, 0.1, 2.7).yaw)
    back = bicycle_step(state, -0.5, 0.0, 0.1, 2.7, steer_rate=0.35)
    assert back.steer == pytest.approx(0.14)


def test_the_imus_path_over_each_bicycle_step_integrates_to_the_bicycles_own_motion_in_a_lane_change():
    """The closed loop moves the car by ``bicycle_step`` and gives the body and the IMU
    ``step_motion``'s path over the same step: the path's acceleration, integrated tick by tick in
    the world's axes, keeps the bicycle's velocity (speed along heading + slip) and its positions
    through a 3 s lane change at 8 m/s (slip up to 3 deg, 0.4 m/s sideways). With the slip held
    over each tick the velocity's turn by the slip's change is lost."""
    from dataclasses import replace

    from ladfn_sumo.control.vehicle import step_motion

    dt, wheelbase = 0.1, 2.7

    def velocity(state):
        course = state.yaw + math.atan(0.5 * math.tan(state.steer))
        return state.speed * np.array([math.cos(course), math.sin(course)])

    states = [BicycleState(0.0, 0.0, 0.0, 8.0)]
    for k in range(30):
        steer = 0.103 * math.sin(2 * math.pi * (k + 1) * dt / 3.0)
        states.append(bicycle_step(states[-1], steer, 0.0, dt, wheelbase, steer_rate=0.35))
    assert max(abs(math.atan(0.5 * math.tan(s.steer))) for s in states) > math.radians(2.8)
    for held in (False, True):
        v, p = velocity(states[0]), np.array([states[0].x, states[0].y])
        worst_v = worst_p = 0.0
        for before, after in zip(states[:-1], states[1:]):
            motion = step_motion(before, after, dt)
            motion = replace(motion, slip_rate=0.0) if held else motion
            tau = np.linspace(0.0, dt, 401)
            rate = motion.yaw_rate_at(tau)
            yaw = motion.yaw + np.r_[0.0, np.cumsum(0.5 * np.diff(tau) * (rate[1:] + rate[:-1]))]
            local = motion.acceleration_at(tau)
            world = np.column_stack([np.cos(yaw) * local[:, 0] - np.sin(yaw) * local[:, 1],
                                     np.sin(yaw) * local[:, 0] + np.cos(yaw) * local[:, 1]])
            speeds = v + np.r_[[np.zeros(2)], np.cumsum(0.5 * np.diff(tau)[:, None] * (world[1:] + world[:-1]), axis=0)]
            p = p + np.trapezoid(speeds, tau, axis=0)
            v = speeds[-1]
            worst_v = max(worst_v, float(np.linalg.norm(v - velocity(after))))
            worst_p = max(worst_p, float(np.linalg.norm(p - [after.x, after.y])))
        if held:
            assert worst_v > 0.3, worst_v
        else:
            assert worst_v < 0.02 and worst_p < 0.01, (worst_v, worst_p)
