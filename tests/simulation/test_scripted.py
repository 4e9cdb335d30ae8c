"""The scripted ego (open-loop drives: the calibration, the benchmarks) rolls as a kinematic
car, and turns through a bend drawn as a polyline at the bend's rate, not by each segment's
angle at its vertices."""

import math
from pathlib import Path

import numpy as np

from ladfn_sumo.simulation.network import load_network, route_frame
from ladfn_sumo.simulation.scripted import ScriptedEgo

ROOT = Path(__file__).resolve().parents[2]


def _ego(net: str) -> ScriptedEgo:
    network = load_network(ROOT / "networks" / "calib" / net)
    return ScriptedEgo(route_frame(network, ("main",), net), 30.0, 0.0, 8.0)


def test_through_a_polyline_bend_the_yaw_turns_at_the_bends_rate():
    """The bare bend (60 m radius, drawn every 1.5 deg): at 8 m/s the yaw turns 7.6 deg/s;
    each 0.1 s tick turns within 10 % of that, where the segments' own headings would jump
    1.5 deg at a vertex and stand still between."""
    ego = _ego("calib_bend.net.xml")
    t = np.arange(8.0, 14.0, 0.1)  # in the bend: 50 m of straight from 30 m, then 94 m of arc
    turns = np.degrees(np.diff(np.unwrap([ego.pose(tau)[2] for tau in t])))
    rate = math.degrees(8.0 / 60.0) * 0.1
    assert np.all(np.abs(turns - rate) < 0.1 * rate), turns


def test_on_a_straight_road_the_yaw_is_the_roads():
    ego = _ego("calib.net.xml")
    assert all(ego.pose(tau)[2] == 0.0 for tau in np.arange(0.0, 15.0, 0.1))


def _rolled(ego: ScriptedEgo, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The box centre's poses at t, and by finite differences its velocity and the rear axle's,
    in the car's axes (forward, left) at each interval's middle."""
    poses = np.array([ego.pose(tau) for tau in t])
    heading = np.column_stack([np.cos(poses[:, 2]), np.sin(poses[:, 2])])
    rear = poses[:, :2] - 0.5 * ego.wheelbase * heading
    yaw = 0.5 * (poses[1:, 2] + poses[:-1, 2])
    axes = np.stack([np.column_stack([np.cos(yaw), np.sin(yaw)]), np.column_stack([-np.sin(yaw), np.cos(yaw)])], 1)
    dt = np.diff(t)[:, None]
    local = lambda p: np.einsum("nij,nj->ni", axes, np.diff(p, axis=0) / dt)  # noqa: E731
    return poses, local(poses[:, :2]), local(rear)


def test_the_rear_axle_rolls_along_the_heading_through_a_bend_and_a_lane_change():
    """A kinematic car's rear wheels do not slide: their velocity has no sideways part. The
    box held on the line with the line's heading slid its rear axle sideways at the yaw rate
    times half the wheelbase (0.8 m/s in the 15 m lane change at 8 m/s); rolled, what is left
    is the finite differences' own error (millimetres a second)."""
    t = np.arange(0.0, 20.0, 0.01)
    bend = _ego("calib_bend.net.xml")
    network = load_network(ROOT / "networks" / "calib" / "calib.net.xml")
    change = ScriptedEgo(route_frame(network, ("main",), "calib.net.xml"), 30.0, 0.0, 8.0, 2.0, ((40.0, 3.5, 15.0),))
    for ego in (bend, change):
        _, box, rear = _rolled(ego, t)
        assert np.max(np.abs(rear[:, 1])) < 0.005, np.max(np.abs(rear[:, 1]))
        assert np.max(np.abs(box[:, 1])) > 0.1  # the box centre, ahead of the axle, does move sideways
    frenet = bend.frame.to_frenet(np.array([bend.pose(tau)[:2] for tau in t]) - 0.5 * bend.wheelbase * np.column_stack(
        [np.cos([bend.pose(tau)[2] for tau in t]), np.sin([bend.pose(tau)[2] for tau in t])]))
    assert np.max(np.abs(frenet[:, 1])) < 0.01  # the rear axle keeps to the line it rolls along


def test_the_box_centre_moves_at_the_bicycles_slip_angle_and_speed():
    """Half the wheelbase ahead of a rolling rear axle the velocity's angle from the heading is
    atan(curvature x wheelbase / 2) and its speed the axle's over cos of that: what
    ScriptedEgo.slip and box_speed give the IMU and the wheel-speed sensor (PlanarMotion)."""
    ego = _ego("calib_bend.net.xml")
    t = np.arange(8.0, 14.0, 0.01)
    _, box, _ = _rolled(ego, t)
    middle = t[:-1] + 0.005
    slip = np.array([ego.slip(tau) for tau in middle])
    assert np.allclose(slip, math.atan(0.5 * 2.7 / 60.0), rtol=0.05)  # in the arc
    assert np.allclose(np.arctan2(box[:, 1], box[:, 0]), slip, atol=2e-4)
    assert np.allclose(np.hypot(box[:, 0], box[:, 1]), [ego.box_speed(tau) for tau in middle], rtol=1e-3)


def test_the_acceleration_the_imu_is_given_integrates_to_the_box_centres_velocity_through_a_lane_change():
    """The calibration's ticks (``_motion``: the slip at both ends) carry the slip's rate into the
    acceleration, so the box centre's acceleration, integrated tick by tick in the world's axes,
    keeps its velocity (finite differences of the poses) through a 15 m lane change; with the
    slip held over each tick the velocity's turn by the slip (up to 6 deg, 0.8 m/s sideways)
    is lost."""
    from dataclasses import replace

    from ladfn_sumo.experiments.calibration import _motion

    network = load_network(ROOT / "networks" / "calib" / "calib.net.xml")
    ego = ScriptedEgo(route_frame(network, ("main",), "calib.net.xml"), 30.0, 0.0, 8.0, 2.0, ((40.0, 3.5, 15.0),))
    dt, n = 0.1, 20

    def velocity(t):  # the box centre's, world axes
        a, b = np.array(ego.pose(t - 1e-4)[:2]), np.array(ego.pose(t + 1e-4)[:2])
        return (b - a) / 2e-4

    for held, bound in ((False, 0.02), (True, None)):
        v = velocity(5.5)
        worst = 0.0
        for k in range(n):  # 5.5 s to 7.5 s: through the lane change
            t = 5.5 + k * dt
            motion = _motion(ego, t, dt)
            motion = replace(motion, slip_rate=0.0) if held else motion
            tau = np.linspace(0.0, dt, 201)
            yaw = motion.yaw + np.r_[0.0, np.cumsum(0.5 * np.diff(tau) * (motion.yaw_rate_at(tau)[1:]
                                                                          + motion.yaw_rate_at(tau)[:-1]))]
            local = motion.acceleration_at(tau)
            world = np.column_stack([np.cos(yaw) * local[:, 0] - np.sin(yaw) * local[:, 1],
                                     np.sin(yaw) * local[:, 0] + np.cos(yaw) * local[:, 1]])
            v = v + np.trapezoid(world, tau, axis=0)
            worst = max(worst, float(np.linalg.norm(v - velocity(t + dt))))
        if held:
            assert worst > 0.3, worst
        else:
            assert worst < bound, worst
