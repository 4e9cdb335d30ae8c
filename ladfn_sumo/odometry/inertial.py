"""What ``loam`` takes from the car's IMU (``loam.imu``), as LOAM's own implementation and
its LIDAR-inertial successors (LIO-SAM, FAST-LIO) do:

- ``gyro``: the rotation of the guess between sweeps and of each sweep's deskew from the
  integrated gyro; the constant-velocity guess keeps only its translation. The gyro's
  bias is the mean of the samples at standstill (the car starts from rest: the pre-roll
  before the start) and is then tracked against the LIDAR's rotation, slowly (``bias_gain``
  a sweep), so the LIDAR, not the simulator, says what the bias is — about the axes the
  LIDAR registers: in ``full`` only yaw (roll and pitch are the attitude's own, and what the
  gravity filter turns them by is no word of the LIDAR's on the gyro).
- ``full``: also roll and pitch from the IMU's attitude — the gyro's integrated rotation,
  held to gravity — and the registration moves only yaw and translation. Gravity: the up
  direction of the odometry frame is the mean specific force at standstill (a constant
  accelerometer bias is part of this reference: exact while the car keeps its heading, off
  by the bias's horizontal part times the heading change otherwise). Each sweep the
  specific force of the last ``window`` seconds, turned into the odometry frame with the
  estimated orientations, less the car's own acceleration over the window (from the
  estimator's velocity at the IMU's lever arm, as LIDAR-inertial odometries take it out)
  gives the up direction the attitude implies; a small error-state Kalman filter takes the
  attitude's tilt error and the accelerometer's horizontal bias from its angle to the
  reference (the bias separable once the heading has changed; a window trusted less the
  more the car's own acceleration over it, ``OWN_NOISE``) and turns the attitude back.
"""

from __future__ import annotations

from collections import deque

import numpy as np
from scipy.spatial.transform import Rotation

from ladfn_sumo.sensor.imu import ImuSamples

ENDS = 5  # sweeps whose mean velocity opens and closes a gravity window
# The gravity filter's figures (the estimator's own, not the simulator's): how fast the tilt error
# may wander a sweep, how the accelerometer bias may [m/s^2], its prior (about 10 mg), and the
# noise of a window's up direction from the estimator's velocity [m/s^2] (a 2 s window at 8 m/s)
TILT_WALK, BIAS_WALK, BIAS_PRIOR, WINDOW_NOISE = np.radians(0.003), 1e-5, 0.1, 0.02
# The car's own acceleration over a window, from the LIDAR's velocity, is trusted to this share of it: the LIDAR's
# speed is least sure when it changes (the start ramp's windows: 4-9 % off on the calibration's rich stretch, up to
# 20 % with far facades or vans that start with the car), and a tenth of a degree of tilt is 0.017 m/s^2
OWN_NOISE = 0.1
GATE = 4.0  # [sigma] a window's up direction further from the prediction is not used


class Inertial:
    def __init__(self, mode: str, bias_gain: float, window: float) -> None:
        self.mode = mode  # "gyro" or "full"
        self.bias_gain, self.window = bias_gain, window
        self.bias: np.ndarray | None = None  # [rad/s] the gyro's, IMU axes
        self.up: np.ndarray | None = None  # [m/s^2] the specific force at standstill, odometry frame
        self.extrinsic = np.eye(3)  # the IMU's axes in the LIDAR's
        self.lever = np.zeros(3)  # [m] the IMU's position in the LIDAR frame
        self.sweep = np.eye(3)  # this sweep's rotation (LIDAR frame, start -> end) from the gyro
        self.duration = 0.0  # [s] this sweep's
        self.attitude = np.eye(3)  # the LIDAR's orientation in the odometry frame from the IMU (full)
        self._force = np.zeros(3)  # this sweep's mean specific force, LIDAR frame at the sweep's end
        self._history: deque = deque()  # (end time, mean force in the odometry frame, sensor position, orientation)
        self._bias = np.zeros(2)  # [m/s^2] the accelerometer's (x, y) beyond the reference's, IMU = LIDAR axes
        self._cov = np.diag([np.radians(0.5) ** 2] * 2 + [BIAS_PRIOR**2] * 2)
        self._first = True

    @property
    def holds_tilt(self) -> bool:
        """Roll and pitch come from the IMU's attitude (``full``, once gravity is known)."""
        return self.mode == "full" and self.up is not None

    def add(self, samples: ImuSamples) -> None:
        """The samples delivered with a sweep (the first: with the pre-roll at standstill)."""
        self.extrinsic, self.lever = samples.extrinsic[:3, :3], samples.extrinsic[:3, 3]
        rest = samples.rest
        if self.bias is None:
            self.bias = samples.gyro[rest].mean(axis=0) if rest.any() else np.zeros(3)
            if rest.any():
                self.up = self.extrinsic @ samples.accel[rest].mean(axis=0)  # the sensor's axes at rest
        moving = ~rest
        if not moving.any():
            self.sweep, self.duration, self._force = np.eye(3), 0.0, self.extrinsic @ samples.accel.mean(axis=0)
            return
        times = samples.time[moving]
        steps = np.diff(np.r_[times[0] - (times[1] - times[0] if len(times) > 1 else 0.0), times])
        turns = Rotation.from_rotvec((samples.gyro[moving] - self.bias) * steps[:, None])
        total, to_end = Rotation.identity(), []  # to_end: each sample's axes turned to the sweep's end
        for turn in turns[::-1]:
            to_end.append(total)
            total = turn * total
        self.duration = float(steps.sum())
        self.sweep = self.extrinsic @ total.as_matrix() @ self.extrinsic.T
        at_end = Rotation.concatenate(to_end[::-1]).inv().apply(samples.accel[moving])
        self._force = self.extrinsic @ at_end.mean(axis=0)
        if self._first:  # the odometry frame is the first sweep's end, where the body may have moved already
            if self.up is not None:
                self.up = self.sweep.T @ self.up
            self._first = False
        else:
            self.attitude = self.attitude @ self.sweep

    def rotation_vector(self) -> np.ndarray:
        """This sweep's rotation (LIDAR frame) as a rotation vector [rad]."""
        return Rotation.from_matrix(self.sweep).as_rotvec()

    def acceleration(self, previous: np.ndarray) -> np.ndarray:
        """[m/s^2] this sweep's mean acceleration in the odometry frame: its specific force
        turned by the orientation at its end (``previous``, the last sweep's end pose, turned
        by the gyro), less the specific force at standstill (gravity, and the accelerometer's
        bias with it)."""
        return previous[:3, :3] @ self.sweep @ self._force - self.up

    def with_tilt(self, pose: np.ndarray) -> np.ndarray:
        """``pose`` with the attitude's roll and pitch and its own yaw (z-y-x angles)."""
        out = pose.copy()
        yaw = Rotation.from_matrix(pose[:3, :3]).as_euler("ZYX")[0]
        _, pitch, roll = Rotation.from_matrix(self.attitude).as_euler("ZYX")
        out[:3, :3] = Rotation.from_euler("ZYX", [yaw, pitch, roll]).as_matrix()
        return out

    def registered(self, time: float, previous: np.ndarray, pose: np.ndarray) -> None:
        """The sweep's registered end ``pose`` at ``time`` (odometry frame; ``previous``: the last
        sweep's): the gyro's bias follows the LIDAR's rotation; in ``full`` the attitude takes
        the pose's yaw and turns its roll and pitch towards gravity."""
        if self.duration > 0.0:
            turn = (previous[:3, :3].T @ pose[:3, :3])
            error = Rotation.from_matrix(self.sweep.T @ turn).as_rotvec() / self.duration  # [rad/s], LIDAR axes
            if self.holds_tilt:  # the rows moved only yaw: roll and pitch are the attitude's, not the LIDAR's word
                axis = pose[:3, :3].T @ self.up / np.linalg.norm(self.up)
                error = (error @ axis) * axis
            if np.linalg.norm(error) < np.radians(2.0):  # a failed registration says nothing about the gyro
                self.bias = self.bias - self.bias_gain * (self.extrinsic.T @ error)
        if not self.holds_tilt:
            return
        self.attitude = pose[:3, :3].copy()
        history = self._history
        imu_at = pose[:3, 3] + pose[:3, :3] @ self.lever  # the velocity is the IMU's, where the force is felt
        history.append((time, pose[:3, :3] @ self._force, imu_at, pose[:3, :3].copy()))
        while history[-1][0] - history[0][0] > self.window + 1e-9:
            history.popleft()
        if len(history) > 4 * ENDS and history[-1][0] - history[0][0] > 0.9 * self.window:
            self._update(*self._window())

    def _window(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The up direction the poses imply over the window — the forces turned into the
        odometry frame, less the car's own acceleration: the change between the mean
        velocities of the IMU's point over the window's first and last ``ENDS`` sweeps, the
        forces weighted by the same trapezoid so both average alike — the window's mean
        orientation (which turns a bias of the accelerometer's into the odometry frame) and
        that own acceleration."""
        history, m = self._history, ENDS
        times = np.array([h[0] for h in history])
        positions = np.array([h[2] for h in history])
        forces = np.array([h[1] for h in history])[1:]  # each over (t_{i-1}, t_i]
        turns = np.array([h[3] for h in history])[1:]
        dv = (positions[-1] - positions[-1 - m]) / (times[-1] - times[-1 - m]) - \
            (positions[m] - positions[0]) / (times[m] - times[0])
        i = np.arange(1, len(forces) + 1)
        weight = np.minimum(np.minimum(i - 0.5, len(forces) - i + 0.5) / m, 1.0) * np.diff(times)
        total = weight.sum()
        return (weight @ forces - dv) / total, np.einsum("i,ijk->jk", weight, turns) / total, dv / total

    def _update(self, implied: np.ndarray, turn: np.ndarray, own: np.ndarray) -> None:
        """An error-state Kalman update of (the attitude's tilt error about x and y, the
        accelerometer bias's x and y): implied - reference = tilt x up + (turn - I) bias,
        the bias (part of the reference at rest) separable once the heading has changed.
        The tilt found is taken out of the attitude at once; the bias is kept."""
        g = float(np.linalg.norm(self.up))
        h = np.zeros((2, 4))
        h[0, 1], h[1, 0] = g, -g
        h[:, 2:] = (turn - np.eye(3))[:2, :2]
        self._cov[:2, :2] += np.eye(2) * TILT_WALK**2
        self._cov[2:, 2:] += np.eye(2) * BIAS_WALK**2
        residual = (implied - self.up)[:2] - h[:, 2:] @ self._bias
        noise = WINDOW_NOISE**2 + (OWN_NOISE * np.linalg.norm(own[:2])) ** 2  # a window's, [m/s^2]^2
        s = h @ self._cov @ h.T + np.eye(2) * (noise * self.window / 0.1)  # overlapping windows
        if residual @ np.linalg.solve(s, residual) > GATE**2:
            return  # a window the estimator's velocity got wrong (a registration that slipped): no word on tilt
        gain = self._cov @ h.T @ np.linalg.inv(s)
        x = gain @ residual
        self._cov = (np.eye(4) - gain @ h) @ self._cov
        self._bias = self._bias + x[2:]
        correction = Rotation.from_rotvec([-x[0], -x[1], 0.0]).as_matrix()
        self.attitude = correction @ self.attitude
        # the window's forces as the corrected attitude turns them: the next windows must not take it out again
        self._history = deque((t, correction @ f, p, correction @ r) for t, f, p, r in self._history)
