"""What loam takes from the IMU (``odometry/inertial.py``) against analytic motion: a body
that rolls and pitches on its springs, read by an exact IMU at a lever arm from the LIDAR,
and a registration that returns the true yaw and position (the attitude's roll and pitch
its own, as with ``imu: full``)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from ladfn_sumo.odometry.inertial import Inertial
from ladfn_sumo.sensor.imu import GRAVITY, ImuSamples

DT, PER_SWEEP = 0.1, 20  # a sweep, and 200 Hz samples in it
SPEED = 8.0  # [m/s]
GO = -0.05  # [s] the car starts half-way through the first sweep (whose end is the odometry frame)
UP = np.array([0.0, 0.0, GRAVITY])


def _sway(t: np.ndarray, amplitude: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Roll and pitch of a sprung body swaying from rest (1.2 and 1.5 Hz, up to twice
    ``amplitude`` rad) and their first and second derivatives, each (n, 2)."""
    w = 2 * np.pi * np.array([1.2, 1.5])
    phase = np.outer(t, w)
    return amplitude * (1 - np.cos(phase)), amplitude * w * np.sin(phase), amplitude * w**2 * np.cos(phase)


def _truth(t: np.ndarray, amplitude: float, lever: np.ndarray, accel: float | None):
    """The LIDAR's pose (straight along x from rest at t <= ``GO`` to 8 m/s, at once or at
    ``accel`` [m/s^2], the body swaying once moving) and the exact IMU samples at ``lever``
    (LIDAR frame): rotations (n,), LIDAR positions (n, 3), gyro (n, 3) and specific force
    (n, 3) in the IMU = LIDAR axes."""
    moving, tau = t > GO, np.maximum(t - GO, 0.0)
    angle, rate, _ = (a * moving[:, None] for a in _sway(t - GO, amplitude))
    rotation = Rotation.from_euler("YX", angle[:, ::-1])  # R = R_y(pitch) R_x(roll)
    if accel is None:
        x, ahead = SPEED * tau, np.zeros(len(t))
    else:
        ramp = SPEED / accel
        x = 0.5 * accel * np.minimum(tau, ramp) ** 2 + SPEED * np.maximum(tau - ramp, 0.0)
        ahead = np.where(moving & (tau < ramp), accel, 0.0)
    position = np.c_[x, np.zeros(len(t)), np.full(len(t), 1.8)]
    # the body's angular velocity in its axes for R_y(pitch) R_x(roll): (roll', pitch' cos(roll), -pitch' sin(roll))
    roll = angle[:, 0]
    gyro = np.c_[rate[:, 0], rate[:, 1] * np.cos(roll), -rate[:, 1] * np.sin(roll)]
    # the IMU point's acceleration: d^2/dt^2 (R lever), by finite differences of the exact R(t) (1e-4 s)
    h = 1e-4

    def at(shift: float) -> np.ndarray:
        a, _, _ = _sway(t + shift - GO, amplitude)
        return Rotation.from_euler("YX", (a * ((t + shift) > GO)[:, None])[:, ::-1]).apply(lever)

    second = (at(h) - 2 * at(0.0) + at(-h)) / h**2
    force = rotation.inv().apply(second + UP + np.c_[ahead, np.zeros((len(t), 2))])
    return rotation, position, gyro, force


def _drive(seconds: float, amplitude: float, lever: tuple[float, float, float], tilt_error: float = 0.0,
           windows: list | None = None, accel: float | None = None, lag: float = 0.0):
    """1 s at rest (the pre-roll), then ``seconds`` along x to 8 m/s (at once, or at ``accel``).
    Each sweep the registration returns the true yaw, the position ``lag`` seconds before (a
    speed that lags its changes) and the attitude's roll and pitch; ``tilt_error`` [rad] is put
    into the attitude's pitch after the first sweep. The attitude's roll and pitch errors per
    sweep [deg] and the gyro bias at the end [rad/s]; ``windows`` collects each gravity
    window's implied up less the reference up [m/s^2]."""
    inertial = Inertial("full", 0.02, 2.0)
    extrinsic = np.eye(4)
    extrinsic[:3, 3] = lever
    errors, previous = [], np.eye(4)
    for k in range(int(round(seconds / DT)) + 1):
        first = k == 0
        t = (np.arange(-PER_SWEEP * 10 if first else 0, PER_SWEEP) + 1) * DT / PER_SWEEP + (k - 1) * DT
        rotation, position, gyro, force = _truth(t, amplitude, np.array(lever), accel)
        inertial.add(ImuSamples(t, gyro, force, t <= GO, extrinsic))
        truth = np.eye(4)
        truth[:3, :3], truth[:3, 3] = rotation[-1].as_matrix(), position[-1]
        if first:
            start = truth
            if tilt_error:
                inertial.attitude = Rotation.from_euler("Y", tilt_error).as_matrix() @ inertial.attitude
            continue
        true_pose = np.linalg.inv(start) @ truth
        pose = inertial.with_tilt(true_pose)  # the rows move yaw and translation only
        late = _truth(t[-1:] - lag, amplitude, np.array(lever), accel)[1][0]  # the LIDAR's position lag s ago
        pose[:3, 3] = (np.linalg.inv(start) @ np.r_[late, 1.0])[:3]
        inertial.registered(float(t[-1]), previous, pose)
        if windows is not None and len(inertial._history) > 20:
            windows.append(inertial._window()[0] - inertial.up)
        error = Rotation.from_matrix(true_pose[:3, :3].T @ inertial.attitude).as_euler("ZYX", degrees=True)
        errors.append(error[[2, 1]])
        previous = pose
    return np.array(errors), inertial.bias


def test_the_gravity_filters_corrections_are_not_taken_for_a_gyro_bias():
    """An attitude 0.3 deg off in pitch at the start, an exact gyro: the filter turns the
    attitude back, and the gyro's bias stays at its standstill value (zero) — the LIDAR's rows
    moved only yaw, so the tilt the filter takes out is not the LIDAR's word on the gyro.
    (Taken as one, the bias learnt the corrections and put them back: pitch stayed off.)"""
    errors, bias = _drive(20.0, 0.0, (0.0, 0.0, -1.3), tilt_error=np.radians(0.3))
    assert abs(errors[0, 1]) == pytest.approx(0.3, abs=0.01)
    assert np.abs(errors[-20:]).max() < 0.03, errors[-20:]
    assert np.abs(np.degrees(bias)).max() < 1e-4, np.degrees(bias)


def test_the_gravity_window_takes_the_imus_own_velocity_at_its_lever_arm():
    """The body sways up to 2 deg in roll and pitch on its springs and the IMU sits 1.3 m
    below the LIDAR: with the true poses every gravity window's implied up is the reference
    to 1 cm/s^2 (5 mm/s^2 measured) and the attitude stays within 0.08 deg. (The IMU's point
    moves by up to 0.2 m/s more than the LIDAR's; with the LIDAR's velocity the windows were
    6-7 cm/s^2 off and the roll 0.19 deg.)"""
    windows: list = []
    errors, _ = _drive(8.0, np.radians(1.0), (0.3, 0.2, -1.3), windows=windows)
    residual = np.abs(np.array(windows)[:, :2]).max()
    assert residual < 0.01, residual
    assert np.abs(errors).max() < 0.08, np.abs(errors).max(axis=0)


def test_a_window_the_car_accelerates_through_moves_the_tilt_little(monkeypatch):
    """From rest to 8 m/s at 4 m/s^2 with the LIDAR's position half a sweep late (its speed
    lags its changes, as the start ramp's did on the calibration: windows 4-9 % off): the
    windows over the ramp are trusted the less the more the car accelerates in them, and 6 s
    later the pitch is within 0.05 deg of the truth; trusted as windows at cruise, it is still
    0.2 deg off (and was 0.6 deg)."""
    import ladfn_sumo.odometry.inertial as inertial

    errors, _ = _drive(8.0, 0.0, (0.0, 0.0, -1.3), accel=4.0, lag=0.05)
    assert abs(errors[-1, 1]) < 0.05 and np.abs(errors).max() < 0.3, (errors[-1], np.abs(errors).max())
    monkeypatch.setattr(inertial, "OWN_NOISE", 0.0)
    trusting, _ = _drive(8.0, 0.0, (0.0, 0.0, -1.3), accel=4.0, lag=0.05)
    assert abs(trusting[-1, 1]) > 0.2 and np.abs(trusting).max() > 0.5
