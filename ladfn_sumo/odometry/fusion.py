"""``loam``'s fused estimate (``loam.imu: graph``), as car-borne LIDAR-inertial systems make
it (LIO-SAM: Shan et al., IROS 2020): one GTSAM factor graph, solved incrementally by iSAM2
(Kaess et al., IJRR 2012) at each sweep, of

- a state per sweep, at its end: the LIDAR's pose and velocity in the odometry frame and the
  IMU's gyro and accelerometer biases;
- the IMU's samples between two sweeps, preintegrated on the manifold (Forster et al., IEEE
  T-RO 2017; ``CombinedImuFactor``, the biases a random walk) with the IMU's pose in the
  LIDAR frame (the lever arm's centripetal terms are GTSAM's, its angular acceleration's
  ours: ``predict``);
- the rear wheels' speed at the sweep's end: the rear axle's velocity in the car's axes
  (the LIDAR's, turned by the gyro's rate to the axle), forward the two wheels' mean over
  the wheels' scale (one unknown of the run: the effective radius's error, which the graph
  would otherwise take for an accelerometer bias, and that for a tilt), across and up zero
  — the non-holonomic constraint of a rolling car — but for the body's expected pitch
  (squat and dive) and roll (in a bend) on its springs;
- the scan-to-map registration's rows (``loam.py``), their cost linearised at the
  registration's solution: the normal-equation matrix J^T W J and the gradient J^T W r over
  the residuals' variance (``rows_factor``): a direction no row pins carries no weight, and
  the graph keeps the IMU's and the wheels' word there — no floor, no threshold.

The registration starts from the graph's prediction (the last state moved by the
preintegrated IMU) and deskews with its rotation, as LIO-SAM's scan-to-map takes the IMU
odometry's guess; with ``prior`` it also takes the prediction's covariance as its prior, an
iterated filter's update (FAST-LIO: Xu & Zhang, RA-L 2021), so that where the rows pin
nothing (a bare road's along-track) the solution stays with the prediction instead of
sliding to whatever a few rows say — and the graph gets the rows' cost alone (their
gradient there says what the prior held against them), the prediction not counted twice.
The odometry frame is the first sweep's end. Its tilt from gravity is not known: at
standstill (the pre-roll) the accelerometer reads gravity in the IMU's axes plus its bias, and
a tilt of b/g and a horizontal bias b read the same. The graph's states live in a frame level
by that reading (gravity along the mean specific force at standstill, turned to the first
sweep's end by the gyro); the first state's roll and pitch in it are unknowns beside the bias,
tied by the standstill's reading (``_standstill_factor``), each with its prior (the bias the
datasheet's turn-on class). On a straight road the two stay confused and the estimate is as
if the bias were zero; once the car turns, a bias fixed in the car's axes and a tilt fixed in
the world's part, and the graph tells them apart — where a gravity taken as exact would hold
the bias as a tilt that the bend turns under the car, and the map turns into height (the bare
bend (k)). What the graph returns is each state relative to the first (the odometry frame's
own poses), from the states' current estimates; the registration's rows tie the two.
"""

from __future__ import annotations

import cmath
import functools
import math
import time

import gtsam
import numpy as np
from gtsam.symbol_shorthand import B, S, V, X
from pydantic import BaseModel, ConfigDict, Field

from ladfn_sumo.sensor.imu import ImuSamples
from ladfn_sumo.sensor.wheels import WheelSpeeds

GRAVITY = 9.80665  # [m/s^2] a datasheet's g


class GraphSettings(BaseModel):
    """The graph's figures: the estimator's own (a datasheet's and a car's), not the simulator's."""

    model_config = ConfigDict(extra="forbid")

    # The IMU (ASM330LHH datasheet, as sensor/imu.py): noise densities, scaled for what preintegration does not
    # model (the scale-factor errors, 1 %, the sprung body's vibration between samples). The scale is the
    # calibration's: 10 before the lever arm's tangential term was taken out (``predict``), which then left the
    # straight stretches' motions inside their 95 % bound 99-100 % of the time (under-confident); 6 puts replays of
    # (a) and (h) at 97 %, the bend (k) at 93 and the sharp lane change (g) at 90 (chosen on those calibration
    # stretches themselves; the published shares: docs/odometry.md)
    gyro_noise: float = Field(0.005, gt=0.0)  # [deg/s/sqrt(Hz)]
    accel_noise: float = Field(70e-6, gt=0.0)  # [g/sqrt(Hz)]
    noise_scale: float = Field(6.0, ge=1.0)  # the densities the graph takes: the datasheet's times this
    gyro_bias_walk: float = Field(3.0, ge=0.0)  # [deg/h] reached in BIAS_TIME (sensor/imu.py's class figure)
    accel_bias_walk: float = Field(0.05e-3, ge=0.0)  # [g] reached in BIAS_TIME
    gyro_bias_prior: float = Field(0.02, gt=0.0)  # [deg/s] 1 sigma about the mean rate at standstill
    accel_bias_prior: float = Field(0.01, gt=0.0)  # [g] 1 sigma (the zero-g level class), about zero
    # [deg] 1 sigma of the first state's roll and pitch from the standstill's level: the road's grade and cross-fall
    # (to 2-6 %) and the mount's (the standstill's reading then ties them to the accelerometer's bias)
    tilt_prior: float = Field(3.0, gt=0.0)
    # The wheels: the effective radius is off by 0.3-1 % and unknown (sensor/wheels.py), the tone ring quantises
    wheel_scale_prior: float = Field(0.01, gt=0.0)  # 1 sigma of the wheels' scale (the effective radius's error)
    wheel_speed_noise: float = Field(0.002, ge=0.0)  # 1 sigma, a share of the speed (a tooth's pitch error)
    wheel_noise_floor: float = Field(0.03, gt=0.0)  # [m/s] 1 sigma at any speed (a tooth's quantum at 50 Hz)
    wheel_stopped_noise: float = Field(0.2, gt=0.0)  # [m/s] a reading of 0: anything below the sensor's floor
    lateral_noise: float = Field(0.05, gt=0.0)  # [m/s] the rear axle's side slip (tyres, a kinematic car's 0)
    # [deg/g] the rear tyres' slip angle per g of lateral acceleration (their cornering compliance, 2-4 deg/g:
    # Gillespie ch. 6): the lateral noise grows by the speed times that angle in a bend
    rear_slip_gradient: float = Field(3.0, ge=0.0)
    vertical_noise: float = Field(0.02, gt=0.0)  # [m/s] the body's heave and pitch over the axle at steady speed
    # [deg/g] the body's pitch on its springs under a longitudinal acceleration (squat and dive: 1-2.5 on
    # passenger cars, Gillespie ch. 3): the LIDAR's axes then tilt off the road's by that, and its velocity in
    # them has an upward part; the vertical noise grows by it
    pitch_gradient: float = Field(1.5, ge=0.0)
    # [deg/g] the body's outward roll on its springs per g of lateral acceleration (3-7 on passenger cars,
    # Gillespie ch. 3): in a bend the point between the axles moves sideways at the yaw rate times its distance
    # ahead of the rear axle, and in the rolled LIDAR's axes part of that is down — expected, as uncertain again
    roll_gradient: float = Field(4.0, ge=0.0)
    # the body's pitch mode, which lags and overshoots a change of acceleration (Gillespie ch. 5; Milliken ch. 18)
    pitch_frequency: float = Field(1.3, gt=0.0)  # [Hz] its natural frequency (passenger cars 1-1.5)
    pitch_damping: float = Field(0.3, gt=0.0)  # its damping ratio (0.2-0.4)
    # a braked wheel turns slower than it rolls by the deceleration over its tyre's slip stiffness (about 15 wheel
    # loads per unit slip, Pacejka ch. 1): the forward noise grows by that share of the speed
    slip_stiffness: float = Field(15.0, gt=0.0)
    # [m] the body pitches on its springs about a point between the axles (Gillespie ch. 3; the body model's box
    # centre: half the 2.7 m wheelbase): the vertical is held there, where pitching moves the body least, the
    # lateral at the rear axle, where a rolling car does not slide
    pitch_centre_ahead: float = Field(1.35, ge=0.0)
    # The registration: the rows' residual variance (at least ``lidar_noise_floor`` squared) sets the scale; rows
    # share map points and the deskew's error, so the independent rows' information is divided by this
    lidar_noise_floor: float = Field(0.01, gt=0.0)  # [m]
    lidar_inflation: float = Field(30.0, ge=1.0)  # the rows' information over this (they are not independent)
    lidar_tilt: bool = False  # the rows move roll and pitch too (else the graph's IMU holds them)
    # the registration takes the graph's prediction as its prior (an iterated filter's update, FAST-LIO's): where
    # the rows pin nothing (a bare road's along-track) it stays with the IMU and the wheels instead of sliding to
    # whatever the map's few rows say; the graph then takes the rows' cost alone, linearised there
    prior: bool = True


BIAS_TIME = 100.0  # [s] a bias walk's time to reach its instability (sensor/imu.py)
# [rad/s/sqrt(s), m/s^2/sqrt(s)] the least bias walk the graph takes: a stiffer one is a near-equality between
# consecutive biases that iSAM2's factorisation cannot take beside the other factors (indeterminate system)
WALK_FLOOR = (1e-5, 1e-4)
# [m/s] the forward sigma of a reading of 0 while the car moves (no two edges yet at a start): the wheels say nothing
NO_WHEEL_WORD = 1.0
NO_WORD = 1e-6  # information [1/m^2, 1/rad^2] a registration gives a direction no row pins: none, numerically
# iSAM2 relinearises a variable whose estimate moved this far from where its factors were linearised [rad, m, m/s,
# ...]: LIO-SAM's 0.1 — where a turn or a lane change tells the bias from the tilt, the smoother moves every past
# state by a few hundredths, and at 0.01 relinearising them all tripled the graph's time there (the estimate the
# same to the printed digit); the first state, which every registration's factor holds, by its own: its factors'
# Jacobians grow with the distance from it, and its tilt moves by hundredths of a radian in a run
RELINEARISE, RELINEARISE_ORIGIN = 0.1, 0.01


def _pose(k: int) -> int:
    """State ``k``'s pose key: the first state's under its own symbol (``RELINEARISE_ORIGIN``)."""
    return gtsam.symbol("o", 0) if k == 0 else X(k)


def _timed(method):
    """A ``Fusion`` method whose time counts to the graph's (``seconds``: bench_loop's stage)."""
    @functools.wraps(method)
    def timed(self, *args, **kwargs):
        clock = time.perf_counter()
        try:
            return method(self, *args, **kwargs)
        finally:
            self.seconds += time.perf_counter() - clock

    return timed


class Fusion:
    """The graph of one run: ``start`` with the first sweep's samples, then per sweep
    ``predict`` (the guess) and ``update`` (the fused pose)."""

    def __init__(self, settings: GraphSettings) -> None:
        self.settings = settings
        parameters = gtsam.ISAM2Params()
        thresholds = gtsam.ISAM2ThresholdMap()
        for symbol, size in (("x", 6), ("v", 3), ("b", 6), ("s", 1)):
            thresholds.insert((symbol, np.full(size, RELINEARISE)))
        thresholds.insert(("o", np.full(6, RELINEARISE_ORIGIN)))
        parameters.setRelinearizeThreshold(thresholds)
        # QR, not Cholesky: every registration's factor holds its state against the first one's tilt across the
        # distance between them, a lever of hundreds of metres beside the bias's hundredths of a m/s^2, and the
        # normal equations' conditioning (the square of QR's) ended the paper's longer scenes 35 s in as an
        # indeterminate system (scenes 4 and 5, every run)
        parameters.setFactorization("QR")
        self.isam = gtsam.ISAM2(parameters)
        self.k = -1  # the last state's index
        self.params: gtsam.PreintegrationCombinedParams | None = None
        self.pose, self.velocity = gtsam.Pose3(), np.zeros(3)  # the last state's, in the level frame
        self.origin = gtsam.Pose3()  # the first state's, in the level frame: the odometry frame
        self.bias = gtsam.imuBias.ConstantBias()
        self.pim: gtsam.PreintegratedCombinedMeasurements | None = None
        self.predicted: gtsam.NavState | None = None
        self.clock = 0.0  # [s] the last state's time
        self.rate = np.zeros(3)  # [rad/s] the LIDAR's angular velocity at the last sample, its axes (bias taken out)
        self.gyro = np.zeros(3)  # [rad/s] the gyro's last sample (IMU axes), raw
        self.extrinsic = np.eye(4)
        self.resting = False  # the last sample's standstill flag (the car's: its wheels stopped)
        self.body_pitch = (0.0, 0.0)  # [rad, rad/s] the body's pitch mode at pitch_clock (the wheels' model of it)
        self.pitch_clock: float | None = None
        self.seconds = 0.0  # [s] spent in the graph over the run (preintegration, iSAM2): bench_loop's stage

    @property
    def started(self) -> bool:
        return self.k >= 0

    def start(self, imu: ImuSamples, wheels: WheelSpeeds | None) -> None:
        """The first state (the odometry frame's origin) from the first sweep's samples: the
        gyro's bias and the level frame from those at standstill."""
        s = self.settings
        self.extrinsic = imu.extrinsic
        standing = bool(imu.rest.any())
        rest = imu.rest if standing else np.ones(len(imu.time), dtype=bool)
        gyro_bias = imu.gyro[rest].mean(axis=0)
        up = imu.accel[rest].mean(axis=0)  # IMU axes at standstill
        moving = ~rest
        if moving.any():  # the car moved before the first sweep's end: gravity turned to that instant
            steps = np.diff(np.r_[imu.time[rest][-1] if rest.any() else imu.time[0], imu.time[moving]])
            turn = gtsam.Rot3()
            for rate, dt in zip(imu.gyro[moving] - gyro_bias, steps):
                turn = turn.compose(gtsam.Rot3.Expmap(rate * dt))
            up = turn.matrix().T @ up
        self.params = self._parameters(-imu.extrinsic[:3, :3] @ up)  # gravity along the reading, LIDAR axes
        self.bias = gtsam.imuBias.ConstantBias(np.zeros(3), gyro_bias)
        self.clock = float(imu.time[-1])
        self.gyro = np.asarray(imu.gyro[-1], dtype=float)
        self.resting = bool(imu.rest[-1])
        self.k = 0
        graph, values = gtsam.NonlinearFactorGraph(), gtsam.Values()
        # the origin's place and heading are the odometry frame's (a gauge); its roll and pitch in the level frame
        # are unknown where the car stood: the standstill's reading ties them to the accelerometer's bias. Without a
        # standstill (a start at speed) the reading is a moving car's and the level is taken as it is.
        tilt = math.radians(s.tilt_prior) if standing else 1e-4
        pose_sigmas = np.r_[tilt, tilt, [1e-4] * 4]
        graph.add(gtsam.PriorFactorPose3(_pose(0), self.pose, gtsam.noiseModel.Diagonal.Sigmas(pose_sigmas)))
        graph.add(gtsam.PriorFactorVector(V(0), np.zeros(3), gtsam.noiseModel.Isotropic.Sigma(3, 1.0)))
        bias_sigmas = np.r_[[s.accel_bias_prior * GRAVITY] * 3, [math.radians(s.gyro_bias_prior)] * 3]
        graph.add(gtsam.PriorFactorConstantBias(B(0), self.bias, gtsam.noiseModel.Diagonal.Sigmas(bias_sigmas)))
        if standing:  # the reading's own noise: the datasheet's density over the standstill's length
            rate = len(imu.time) / max(float(imu.time[-1] - imu.time[0]), 1e-9)  # [Hz] the samples'
            sigma = s.accel_noise * GRAVITY / math.sqrt(float(rest.sum()) / rate)
            graph.add(_standstill_factor(_pose(0), B(0), up, imu.extrinsic[:3, :3], sigma))
        graph.add(gtsam.PriorFactorDouble(S(0), 1.0, gtsam.noiseModel.Isotropic.Sigma(1, s.wheel_scale_prior)))
        values.insert(S(0), 1.0)
        self._rate(imu)
        if wheels is not None and len(wheels.time):
            graph.add(self._wheel_factor(0, wheels))
        values.insert(_pose(0), self.pose)
        values.insert(V(0), self.velocity)
        values.insert(B(0), self.bias)
        self._solve(graph, values)

    def _parameters(self, gravity: np.ndarray) -> gtsam.PreintegrationCombinedParams:
        s = self.settings
        params = gtsam.PreintegrationCombinedParams(gravity)
        gyro = math.radians(s.gyro_noise) * s.noise_scale  # [rad/s/sqrt(Hz)]
        accel = s.accel_noise * GRAVITY * s.noise_scale  # [m/s^2/sqrt(Hz)]
        params.setGyroscopeCovariance(np.eye(3) * gyro**2)
        params.setAccelerometerCovariance(np.eye(3) * accel**2)
        params.setIntegrationCovariance(np.eye(3) * 1e-8)
        walk_gyro = math.radians(s.gyro_bias_walk / 3600.0) / math.sqrt(BIAS_TIME) * s.noise_scale  # [rad/s/sqrt(s)]
        walk_accel = s.accel_bias_walk * GRAVITY / math.sqrt(BIAS_TIME) * s.noise_scale
        params.setBiasOmegaCovariance(np.eye(3) * max(walk_gyro, WALK_FLOOR[0]) ** 2)
        params.setBiasAccCovariance(np.eye(3) * max(walk_accel, WALK_FLOOR[1]) ** 2)
        params.setBodyPSensor(gtsam.Pose3(self.extrinsic))  # the IMU in the LIDAR frame: the state is the LIDAR's
        return params

    @_timed
    def predict(self, imu: ImuSamples) -> np.ndarray:
        """The next sweep's end pose (4x4) as the last state moved by this sweep's samples.

        GTSAM moves the IMU's specific force to the state's origin (the LIDAR) with the
        lever arm's centripetal term only (``correctMeasurementsBySensorPose``: the body frame
        is taken for the centre of rotation); the arm's tangential term, the angular
        acceleration across it, is taken out here, the acceleration the gyro's change between
        samples (its bias cancels; the differences telescope, so over a sweep the velocity's
        correction is the rate's change across the arm). A car's body rolls into a lane change
        at up to 3 rad/s^2 (the body model's 1.6 Hz roll mode), and across the 1.3 m between
        a console's IMU and a roof's LIDAR that is 4 m/s^2 sideways: left in, the LIDAR's
        predicted motion was off by a third of a m/s and 2 cm a sweep (the lane change (g))."""
        self.pim = gtsam.PreintegratedCombinedMeasurements(self.params, self.bias)
        clock, last = self.clock, self.gyro
        arm = self.extrinsic[:3, :3].T @ self.extrinsic[:3, 3]  # [m] the IMU's place from the LIDAR, IMU axes
        for t, accel, gyro in zip(imu.time, imu.accel, imu.gyro):
            if t > clock:
                span = float(t - clock)
                tangential = np.cross((gyro - last) / span, arm)  # of the IMU's point about the LIDAR's
                self.pim.integrateMeasurement(accel - tangential, gyro, span)
                clock, last = float(t), gyro
        self.clock, self.gyro = clock, np.asarray(last, dtype=float)
        self._rate(imu)
        self.resting = bool(imu.rest[-1]) if len(imu.rest) else False
        self.predicted = self.pim.predict(gtsam.NavState(self.pose, self.velocity), self.bias)
        return self.origin.between(self.predicted.pose()).matrix()

    @_timed
    def prediction_covariance(self) -> np.ndarray:
        """6x6 covariance of the predicted pose about the last state's (a rotation and a
        translation, odometry frame's axes, about the sensor): the preintegrated samples' own
        and the last velocity's over the interval — what the registration may take as its
        prior, the map being placed with the last states."""
        level = self.origin.rotation().matrix().T  # the level frame's axes to the odometry frame's
        rotation = level @ self.pose.rotation().matrix()
        own = np.asarray(self.pim.preintMeasCov())  # [rotation, position, velocity, biases], the last state's axes
        interval = float(self.pim.deltaTij())
        velocity = level @ self.isam.marginalCovariance(V(self.k)) @ level.T
        out = np.zeros((6, 6))
        out[:3, :3] = rotation @ own[:3, :3] @ rotation.T
        out[3:, 3:] = rotation @ own[3:6, 3:6] @ rotation.T + interval**2 * velocity
        return out

    @_timed
    def update(self, registered: np.ndarray | None, information: np.ndarray | None, gradient: np.ndarray | None,
               wheels: WheelSpeeds | None) -> np.ndarray:
        """The fused end pose (4x4) of the sweep just predicted, with its registration's pose
        and the rows' cost there linearised: information (6x6) and gradient (6) over a rotation
        and a translation of the pose in the odometry frame's axes, about the sensor
        (``registration.information`` scaled) — None: the sweep was not registered."""
        k = self.k = self.k + 1
        graph, values = gtsam.NonlinearFactorGraph(), gtsam.Values()
        graph.add(gtsam.CombinedImuFactor(_pose(k - 1), V(k - 1), X(k), V(k), B(k - 1), B(k), self.pim))
        if registered is not None and information is not None:
            graph.add(rows_factor(_pose(0), X(k), registered, information, gradient))  # scan-to-map: LIO-SAM's
        if wheels is not None and len(wheels.time):
            graph.add(self._wheel_factor(k, wheels))
        values.insert(X(k), self.predicted.pose())
        values.insert(V(k), self.predicted.velocity())
        values.insert(B(k), self.bias)
        self._solve(graph, values)
        return self.origin.between(self.pose).matrix()

    @_timed
    def covariance(self) -> np.ndarray:
        """6x6 covariance of the last pose in the odometry frame (relative to the first
        state's, from the two's joint marginal): a rotation and a translation in its axes,
        about the sensor."""
        if self.k == 0:
            return np.zeros((6, 6))
        keys = (_pose(0), X(self.k))
        joint = self.isam.jointMarginalCovariance(gtsam.KeyVector(keys))
        blocks = [[joint.at(a, b) for b in keys] for a in keys]
        relative = self.origin.between(self.pose)
        local = np.hstack([-relative.inverse().AdjointMap(), np.eye(6)])  # d(between)/d(X(0), X(k))
        turn = np.kron(np.eye(2), relative.rotation().matrix())
        return turn @ local @ np.block(blocks) @ local.T @ turn.T

    def increment_covariance(self) -> np.ndarray:
        """6x6 covariance of the last sweep's motion, X(k-1)^-1 X(k) (a rotation and a
        translation in its own axes at the sweep's end: GTSAM's tangent), from the two
        states' joint marginal — what a NEES of the pose increments checks."""
        k = self.k
        keys = (_pose(k - 1), X(k))
        joint = self.isam.jointMarginalCovariance(gtsam.KeyVector(keys))
        blocks = [[joint.at(a, b) for b in keys] for a in keys]
        delta = self.isam.calculateEstimatePose3(keys[0]).between(self.pose)
        turn = np.hstack([-delta.inverse().AdjointMap(), np.eye(6)])  # d(between)/d(X(k-1), X(k))
        return turn @ np.block(blocks) @ turn.T

    def _solve(self, graph: gtsam.NonlinearFactorGraph, values: gtsam.Values) -> None:
        self.isam.update(graph, values)
        k = self.k
        self.pose = self.isam.calculateEstimatePose3(_pose(k))
        self.velocity = np.asarray(self.isam.calculateEstimateVector(V(k)))
        self.bias = self.isam.calculateEstimateConstantBias(B(k))
        self.origin = self.isam.calculateEstimatePose3(_pose(0))

    def _rate(self, imu: ImuSamples) -> None:
        """The LIDAR's angular velocity at the samples' end (its axes), the bias taken out."""
        last = imu.gyro[-min(len(imu.gyro), 4):].mean(axis=0) - self.bias.gyroscope()
        self.rate = self.extrinsic[:3, :3] @ last

    def _pitch(self, accel: float) -> float:
        """[rad] the body's pitch on its springs at the state's instant, nose up: its pitch mode
        (a damped oscillator, ``pitch_frequency`` and ``pitch_damping``) driven since the last
        state towards the gradient's angle at the wheels' acceleration ``accel`` [m/s^2]."""
        s = self.settings
        omega = 2.0 * math.pi * s.pitch_frequency
        target = math.radians(s.pitch_gradient) * accel / GRAVITY
        span = max(self.clock - self.pitch_clock, 0.0) if self.pitch_clock is not None else 0.0
        mode = np.array([[0.0, 1.0], [-omega**2, -2.0 * s.pitch_damping * omega]])  # (angle, rate)' = mode (.)
        # the acceleration held since the last state: the mode's exact response about the angle it settles at
        angle, rate = np.array([target, 0.0]) + _expm2(mode * span) @ (np.asarray(self.body_pitch) - (target, 0.0))
        self.body_pitch, self.pitch_clock = (float(angle), float(rate)), self.clock
        return float(angle)

    def _wheel_factor(self, k: int, wheels: WheelSpeeds) -> gtsam.CustomFactor:
        """The car's velocity in the LIDAR's axes at state ``k``: at the rear axle forward the
        wheels' mean speed of the last report over the wheels' scale and across zero; above the
        pitch centre up as the body's squat or dive under the wheels' acceleration tilts it.
        Called once a state: it moves the body's pitch model on to the state's instant."""
        s = self.settings
        readings = wheels.speed.mean(axis=1)
        reading = float(readings[-1])
        moving = np.flatnonzero(readings > 0.0)  # a jump from 0 to the first reading is no acceleration
        span = float(wheels.time[moving[-1]] - wheels.time[moving[0]]) if len(moving) > 1 else 0.0
        accel = float(readings[moving[-1]] - readings[moving[0]]) / span if span > 0.0 else 0.0
        speed, forward = 0.0, s.wheel_stopped_noise if self.resting else NO_WHEEL_WORD
        if reading > 0.0:
            # a report is the speed over its edges' interval: the window's, its middle half a report's period
            # before it; or, fewer than two edges in a window (below about 4 m/s), the last two edges' period,
            # whose middle is half that period before the last edge — reported again, the same, until the next
            # edge: the last edge is about as many report periods old as the reading has repeated
            period = float(wheels.time[-1] - wheels.time[-2]) if len(wheels.time) > 1 else 0.0
            edge = 2.0 * math.pi * wheels.radius / wheels.teeth / reading  # [s] between two edges at this speed
            if period and edge > period:
                changed = np.flatnonzero(readings != reading)
                repeats = len(readings) - 1 - int(changed[-1]) if len(changed) else len(readings)  # this tick's
                age, spread = (repeats - 0.5) * period + 0.5 * edge, period / math.sqrt(12.0)
            else:
                age, spread = 0.5 * period, edge / math.sqrt(12.0)
            age += self.clock - float(wheels.time[-1])
            speed = max(reading + accel * age, 0.0)
            slip = speed * max(-accel, 0.0) / (s.slip_stiffness * GRAVITY)
            forward = math.hypot(s.wheel_speed_noise * speed, s.wheel_noise_floor, slip, accel * spread)
        # the body pitched nose up under an acceleration (down under braking), towards the gradient's angle as its
        # pitch mode responds: the road's forward velocity has a part along the LIDAR's tilted up axis, expected
        # -speed x pitch, as uncertain again (the car's own figures are a model's)
        squat = speed * self._pitch(accel)
        yaw_rate = float(self.rate[2])
        bend = speed * abs(yaw_rate) / GRAVITY  # [g] the lateral acceleration (speed x yaw rate)
        # rolled outward (left side up in a left turn), the LIDAR's up axis leans towards the bend's outside while
        # the point between the axles moves towards its inside: its velocity has a part down that axis, in either bend
        lean = math.radians(s.roll_gradient) * bend * abs(yaw_rate) * s.pitch_centre_ahead
        vertical = math.hypot(s.vertical_noise, squat, lean)
        lateral = math.hypot(s.lateral_noise, speed * math.radians(s.rear_slip_gradient) * bend)
        measured = np.array([speed, 0.0, -squat - lean])
        axle = np.asarray(wheels.axle, dtype=float)
        spin = np.cross(self.rate, axle)  # the rear axle's velocity beyond the LIDAR's (its forward and lateral)
        spin[2] = np.cross(self.rate, axle + (s.pitch_centre_ahead, 0.0, 0.0))[2]  # the pitch centre's (its vertical)

        def error(factor, values, jacobians):  # scale x (R^T v + spin) - (speed, 0, -squat)
            keys = factor.keys()
            rotation = values.atPose3(keys[0]).rotation().matrix()
            body = rotation.T @ values.atVector(keys[1])
            scale = np.array([values.atDouble(keys[2]), 1.0, 1.0])
            if jacobians is not None:
                jacobians[0] = scale[:, None] * np.hstack([_skew(body), np.zeros((3, 3))])
                jacobians[1] = scale[:, None] * rotation.T
                jacobians[2] = np.array([[body[0] + spin[0]], [0.0], [0.0]])
            return scale * (body + spin) - measured

        noise = gtsam.noiseModel.Diagonal.Sigmas(np.array([forward, lateral, vertical]))
        return gtsam.CustomFactor(noise, [_pose(k), V(k), S(0)], error)


def _standstill_factor(origin: int, bias: int, reading: np.ndarray, extrinsic: np.ndarray,
                       sigma: float) -> gtsam.CustomFactor:
    """The accelerometer's mean reading at standstill (IMU axes, at the first state's instant):
    gravity's reaction turned into the IMU's axes by the first state's attitude in the level
    frame, plus the bias — a tilt and a horizontal bias read the same, and the factor holds
    only their sum; ``extrinsic`` turns IMU axes to the LIDAR's (the state's)."""
    up = extrinsic @ reading  # the level frame's up, scaled: gravity's reaction (the graph's gravity is -up)

    def error(factor, values, jacobians):
        keys = factor.keys()
        attitude = values.atPose3(keys[0]).rotation().matrix()
        seen = attitude.T @ up  # the LIDAR's axes
        if jacobians is not None:  # a turn w of the pose's own axes: R^T up -> R^T up + [R^T up]x w
            jacobians[0] = np.hstack([extrinsic.T @ _skew(seen), np.zeros((3, 3))])
            jacobians[1] = np.hstack([np.eye(3), np.zeros((3, 3))])
        return extrinsic.T @ seen + values.atConstantBias(keys[1]).accelerometer() - reading

    return gtsam.CustomFactor(gtsam.noiseModel.Isotropic.Sigma(3, sigma), [origin, bias], error)


def rows_factor(origin: int, key: int, registered: np.ndarray, information: np.ndarray,
                gradient: np.ndarray) -> gtsam.CustomFactor:
    """The registration's rows' cost about the pose they were solved at (4x4, in the odometry
    frame: the state ``key`` relative to the first, ``origin``), linearised: 0.5 |A d - b|^2,
    A^T A the information and -A^T b the gradient (6x6 and 6 over a rotation about the sensor
    and a translation, the odometry frame's axes, as the registration's coordinates), d the
    pose's offset from the registered one in those coordinates (the rotation's log and the
    translation apart: a metre along the road moves no other coordinate) — a Gaussian whose
    mean is where the rows alone would put the pose, finite or not: a direction no row pins
    carries no weight."""
    local = information + np.eye(6) * NO_WORD
    root = np.linalg.cholesky(0.5 * (local + local.T)).T  # upper: root^T root = information
    pull = np.linalg.solve(root.T, gradient)
    rotation, position = registered[:3, :3].copy(), registered[:3, 3].copy()

    def error(factor, values, jacobians):
        keys = factor.keys()
        first = values.atPose3(keys[0])
        pose = first.between(values.atPose3(keys[1]))  # in the odometry frame
        turned, moved = pose.rotation().matrix(), pose.translation()
        offset = np.r_[gtsam.Rot3.Logmap(gtsam.Rot3(turned @ rotation.T)), moved - position]
        if jacobians is not None:
            # a step (w, v) of the state's own axes: w turned by its rotation, v too; one of the first state's
            # turns the odometry frame against the pose (-w, and the place about it) and moves it (-v)
            jacobians[0] = root @ np.block([[-np.eye(3), np.zeros((3, 3))], [_skew(moved), -np.eye(3)]])
            jacobians[1] = root @ np.kron(np.eye(2), turned)
        return root @ offset + pull

    return gtsam.CustomFactor(gtsam.noiseModel.Unit.Create(6), [origin, key], error)


def _expm2(a: np.ndarray) -> np.ndarray:
    """exp(a) of a real 2x2 matrix in closed form (Cayley-Hamilton): e^m (cosh(q) I +
    sinh(q) / q (a - m I)), m half the trace and q^2 = m^2 - det (q imaginary: cos and sin) —
    scipy's Pade expm costs milliseconds a call, this microseconds."""
    m = 0.5 * (a[0, 0] + a[1, 1])
    q = cmath.sqrt(m * m - (a[0, 0] * a[1, 1] - a[0, 1] * a[1, 0]))
    ratio = cmath.sinh(q) / q if abs(q) > 1e-12 else 1.0
    return (math.exp(m) * (cmath.cosh(q).real * np.eye(2) + ratio.real * (a - m * np.eye(2))))


def _skew(v: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])
