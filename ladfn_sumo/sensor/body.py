"""The car's sprung body, which the LIDAR and the IMU ride: not the box on the road.

The body pitches under longitudinal and rolls under lateral acceleration — in steady state
``gradient x a / g`` — through a damped second-order response per degree of freedom
(heave, pitch, roll), and optionally rides an ISO 8608 road profile: each wheel's height
under its track, heave their mean, pitch the front-rear and roll the left-right difference
over the wheelbase and the track. Pivot: the box centre on the ground. The ground truth
(the sensor's pose) carries this motion; collisions, departures and SUMO keep the box.

Figures (``BodyConfig``), for a passenger car: roll gradient 3-7 deg/g and pitch gradient
about 1-2.5 deg/g (T. D. Gillespie, *Fundamentals of Vehicle Dynamics*, SAE 1992, ch. 7
and 8; W. and D. Milliken, *Race Car Vehicle Dynamics*, SAE 1995, ch. 18), body natural
frequencies 1-1.5 Hz in heave and pitch and 1.5-2 Hz in roll with damping ratios 0.2-0.4
(Gillespie ch. 5). Road classes: ISO 8608:2016, displacement PSD
G_d(n) = G_d(n0) (n / n0)^-2, n0 = 0.1 cycles/m; class A 16e-6 m^3, class B 64e-6 m^3
(each class's geometric mean).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numba import njit
from pydantic import BaseModel, ConfigDict, Field

GRAVITY = 9.80665  # [m/s^2]
ROAD_CLASSES = {"A": 16e-6, "B": 64e-6}  # [m^3] ISO 8608 G_d(n0), geometric mean of the class


class BodyConfig(BaseModel):
    model_config = ConfigDict(extra="forbid")

    enabled: bool = True  # false: the sensor rides the box on a perfect plane (the loop before the body)
    pitch_gradient: float = Field(1.5, ge=0.0)  # [deg/g] nose up per g of acceleration (passenger cars 1-2.5)
    roll_gradient: float = Field(4.0, ge=0.0)  # [deg/g] outward lean per g of lateral acceleration (3-7)
    heave_frequency: float = Field(1.2, gt=0.0)  # [Hz] body natural frequency (1-1.5)
    pitch_frequency: float = Field(1.3, gt=0.0)  # [Hz] (1-1.5)
    roll_frequency: float = Field(1.6, gt=0.0)  # [Hz] (1.5-2)
    damping: float = Field(0.3, gt=0.0, le=2.0)  # damping ratio of each (0.2-0.4)
    roughness: Literal["none", "A", "B"] = "A"  # ISO 8608 road class under the wheels
    wheelbase: float = Field(2.7, gt=0.0)  # [m] (stanley.wheelbase's car)
    track: float = Field(1.6, gt=0.0)  # [m]


@dataclass(frozen=True)
class PlanarMotion:
    """The car's motion over one tick, in the ground plane: a kinematic bicycle whose slip
    angle changes at a constant rate over the tick (from the tick's start to its end), the
    speed changing at a constant rate (never below 0). ``yaw_rate`` etc. at a time ``tau``
    in [0, duration] into the tick.

    The slip's rate belongs in the acceleration: the box centre's velocity points at
    heading + slip, so it turns at the yaw rate plus the slip's rate. Held per tick and
    stepped between ticks, the slip's change would be a turn of the velocity that no
    accelerometer sample holds — an IMU's velocity that misses the centre's sideways
    velocity (speed x slip: 0.8 m/s in a 15 m lane change at 8 m/s)."""

    yaw: float  # [rad] heading of the box at the tick's start
    speed: float  # [m/s] at the start
    accel: float  # [m/s^2] over the tick
    slip: float  # [rad] the velocity's angle from the heading (beta) at the tick's start
    curvature: float  # [rad/m] heading change per metre driven
    duration: float  # [s]
    slip_rate: float = 0.0  # [rad/s] the slip's change over the tick

    @staticmethod
    def between(yaw0: float, yaw1: float, speed0: float, speed1: float, slip: float, duration: float,
                slip1: float | None = None) -> "PlanarMotion":
        """From the headings, speeds and slips (``slip1``: the end's; None: ``slip`` held) at
        the tick's ends; a slip is the velocity's angle from the heading."""
        distance = 0.5 * (speed0 + speed1) * duration
        turn = math.remainder(yaw1 - yaw0, 2 * math.pi)
        return PlanarMotion(yaw0, speed0, (speed1 - speed0) / duration, slip,
                            turn / distance if distance > 1e-9 else 0.0, duration,
                            0.0 if slip1 is None else (slip1 - slip) / duration)

    def speed_at(self, tau: np.ndarray) -> np.ndarray:
        return self.speed + self.accel * tau

    def slip_at(self, tau: np.ndarray) -> np.ndarray:
        return self.slip + self.slip_rate * np.asarray(tau)

    def slip_cos_sin(self, tau: np.ndarray) -> tuple:
        """cos and sin of the slip at ``tau``; a held slip's (a straight, a steady arc) as
        scalars."""
        if self.slip_rate:
            slip = self.slip_at(tau)
            return np.cos(slip), np.sin(slip)
        return math.cos(self.slip), math.sin(self.slip)

    def distance_at(self, tau: np.ndarray) -> np.ndarray:
        return self.speed * tau + 0.5 * self.accel * tau**2

    def yaw_rate_at(self, tau: np.ndarray) -> np.ndarray:
        return self.curvature * self.speed_at(tau)

    def acceleration_at(self, tau: np.ndarray) -> np.ndarray:
        """(n, 2) the box centre's acceleration in the car's axes (x forward, y left):
        along the velocity, and across it the speed times the velocity's turn rate (the yaw
        rate and the slip's)."""
        v, rate = self.speed_at(tau), self.yaw_rate_at(tau) + self.slip_rate
        c, s = self.slip_cos_sin(tau)
        return np.column_stack([self.accel * c - v * rate * s, self.accel * s + v * rate * c])


class RoadProfile:
    """ISO 8608 heights under the left and the right wheel track, along the distance
    driven: a sum of cosines over log-spaced spatial frequencies (wavelengths 0.33-100 m),
    random phases, the tracks independent; tabulated every ``STEP`` (in 100 m pieces, as
    far as the car drives) and read by linear interpolation."""

    STEP = 0.02  # [m] a tenth of the shortest wavelength's quarter
    PIECE = 100.0  # [m]

    def __init__(self, road_class: str, rng: np.random.Generator, components: int = 160) -> None:
        n = np.geomspace(0.01, 3.0, components)  # [cycles/m]
        ratio = (3.0 / 0.01) ** (1.0 / (components - 1))
        width = n * (math.sqrt(ratio) - 1.0 / math.sqrt(ratio))  # [cycles/m] each component's share of the band
        psd = ROAD_CLASSES[road_class] * (n / 0.1) ** -2.0
        self.wavenumber = 2 * math.pi * n  # [rad/m]
        self.amplitude = np.sqrt(2.0 * psd * width)  # [m]
        self.phase = rng.uniform(0.0, 2 * math.pi, (2, components))  # left, right
        self.start = -self.PIECE  # [m] the table covers [start, start + STEP * len)
        self.table = np.zeros((0, 2))

    def height(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(left, right) heights [m] and slopes [m/m] at distances ``s`` (shape kept + (2,))."""
        self._cover(float(np.max(s)))
        at = (np.asarray(s) - self.start) / self.STEP
        k = np.clip(at.astype(np.int64), 0, len(self.table) - 2)
        u = (at - k)[..., None]
        low, high = self.table[k], self.table[k + 1]
        return low + u * (high - low), (high - low) / self.STEP

    def _cover(self, s: float) -> None:
        while self.start + self.STEP * (len(self.table) - 1) < s + 1.0:
            grid = self.start + self.STEP * (len(self.table) + np.arange(int(self.PIECE / self.STEP)))
            arg = np.multiply.outer(grid, self.wavenumber)[:, None, :] + self.phase
            self.table = np.vstack([self.table, np.cos(arg) @ self.amplitude])


@dataclass(frozen=True)
class BodyTrack:
    """The body through a tick, at each sample's time: heave [m], pitch (nose up) and roll
    (left side up) [rad], their rates and accelerations."""

    time: np.ndarray  # (n,) [s] into the tick
    position: np.ndarray  # (n, 3)
    rate: np.ndarray  # (n, 3)
    accel: np.ndarray  # (n, 3)

    @staticmethod
    def still(time: np.ndarray, position: np.ndarray | None = None) -> "BodyTrack":
        """The body at rest at ``position`` (default: level) at every time."""
        zeros = np.zeros((len(time), 3))
        return BodyTrack(time, zeros + (0.0 if position is None else position), zeros, zeros)


@dataclass(frozen=True)
class BodyState:
    """Heave [m], pitch (nose up) [rad], roll (left side up) [rad]; their rates and accelerations."""

    position: np.ndarray  # (3,)
    rate: np.ndarray  # (3,)
    accel: np.ndarray  # (3,)

    def pose(self) -> np.ndarray:
        """4x4 of the body in the car's frame: heave, then pitch, then roll, about the box centre on the ground."""
        heave, pitch, roll = self.position
        cp, sp, cr, sr = math.cos(pitch), math.sin(pitch), math.cos(roll), math.sin(roll)
        pose = np.eye(4)
        # R_y(-pitch) @ R_x(roll): a nose-up pitch is a negative turn about y
        pose[:3, :3] = [[cp, -sp * sr, -sp * cr], [0.0, cr, -sr], [sp, cp * sr, cp * cr]]
        pose[2, 3] = heave
        return pose


class Body:
    """The sprung body's three second-order responses, integrated (RK4) at the IMU's rate
    through each tick: x'' = w^2 (u + x_ss - x) + 2 zeta w (u' - x'), with u the road's input
    and x_ss the inertial steady state."""

    def __init__(self, config: BodyConfig, rng: np.random.Generator) -> None:
        self.config = config
        self.omega = 2 * math.pi * np.array([config.heave_frequency, config.pitch_frequency, config.roll_frequency])
        self.gain = np.radians([0.0, config.pitch_gradient, config.roll_gradient]) / GRAVITY  # [rad per m/s^2]
        self.road = RoadProfile(config.roughness, rng) if config.roughness != "none" else None
        self.travelled = 0.0  # [m] the odometer, where the road profile is read
        standing = PlanarMotion(0.0, 0.0, 0.0, 0.0, 0.0, 1.0)
        self.state = BodyState(self._road(np.zeros(1), standing)[0][0], np.zeros(3), np.zeros(3))  # at rest on the road

    def advance(self, motion: PlanarMotion, substeps: int) -> BodyTrack:
        """Integrate over the tick; the states after each of ``substeps`` equal steps (the
        last: the tick's end)."""
        h = motion.duration / substeps
        taus = 0.5 * h * np.arange(2 * substeps + 1)  # RK4's stage times: every half step
        accel = motion.acceleration_at(taus)
        drive = self.gain * np.column_stack([np.zeros(len(taus)), accel])  # inertial steady state x_ss
        road, road_rate = self._road(taus, motion)
        drive = drive + road
        y = np.concatenate([self.state.position, self.state.rate])
        states = _integrate(y, drive, road_rate, self.omega, self._damp, h, substeps)
        self.state = BodyState(states[-1, 0:3].copy(), states[-1, 3:6].copy(), states[-1, 6:9].copy())
        self.travelled += float(motion.distance_at(motion.duration))
        return BodyTrack(h * np.arange(1, substeps + 1), states[:, 0:3], states[:, 3:6], states[:, 6:9])

    @property
    def _damp(self) -> np.ndarray:
        return 2.0 * self.config.damping * self.omega

    def _road(self, taus: np.ndarray, motion: PlanarMotion) -> tuple[np.ndarray, np.ndarray]:
        """(n, 3) the road's (heave, pitch, roll) under the wheels at times ``taus`` into the tick, and their rates."""
        if self.road is None:
            return np.zeros((len(taus), 3)), np.zeros((len(taus), 3))
        c = self.config
        s = self.travelled + motion.distance_at(taus)
        # (n, 2 axles, 2 tracks)
        z, slope = self.road.height(np.column_stack([s + 0.5 * c.wheelbase, s - 0.5 * c.wheelbase]))
        dz = slope * motion.speed_at(taus)[:, None, None]
        return tuple(np.column_stack([v.mean(axis=(1, 2)), (v[:, 0].mean(axis=1) - v[:, 1].mean(axis=1)) / c.wheelbase,
                                      (v[:, :, 0].mean(axis=1) - v[:, :, 1].mean(axis=1)) / c.track]) for v in (z, dz))


@njit(cache=True)
def _integrate(y, drive, road_rate, omega, damp, h, substeps):  # pragma: no cover - compiled
    """RK4 over ``substeps`` steps of x'' = w^2 (drive - x) + damp (road_rate - x'), the inputs
    given at every half step; (substeps, 9) of position, rate and acceleration after each."""
    out = np.empty((substeps, 9))
    w2 = omega * omega
    for k in range(substeps):
        j = 2 * k
        x, v = y[:3], y[3:]
        a1 = w2 * (drive[j] - x) + damp * (road_rate[j] - v)
        x2, v2 = x + 0.5 * h * v, v + 0.5 * h * a1
        a2 = w2 * (drive[j + 1] - x2) + damp * (road_rate[j + 1] - v2)
        x3, v3 = x + 0.5 * h * v2, v + 0.5 * h * a2
        a3 = w2 * (drive[j + 1] - x3) + damp * (road_rate[j + 1] - v3)
        x4, v4 = x + h * v3, v + h * a3
        a4 = w2 * (drive[j + 2] - x4) + damp * (road_rate[j + 2] - v4)
        y = np.concatenate((x + h / 6.0 * (v + 2.0 * v2 + 2.0 * v3 + v4),
                            v + h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4)))
        out[k, :6] = y
        out[k, 6:] = w2 * (drive[j + 2] - y[:3]) + damp * (road_rate[j + 2] - y[3:])
    return out
