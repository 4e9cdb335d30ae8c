"""The car's wheel-speed sensors: what its ABS reads on every car, here the rear axle's two
wheels — the non-driven axle of a front-wheel-drive car, the one wheel odometry reads
because it does not slip under traction.

Truth at a wheel: the ground speed of its contact point along the car. The kinematic
bicycle's rear axle moves along the heading (``v cos beta``, ``beta`` the slip angle at the
box centre, half the wheelbase ahead of the axle); its wheels, half the track either side,
differ by the yaw rate times the track. A wheel turns at ``(1 + s) u / r_eff``: ``r_eff`` its
effective rolling radius, off the nominal by an error fixed per car (load, wear) and per
wheel (pressure) and unknown to the estimator; ``s`` the longitudinal slip of a braked
wheel, the axle's share of the braking force over its tyres' slip stiffness (an undriven
wheel's slip under traction and rolling resistance is left out: a few hundredths of a per
cent).

The measurement: a tone ring of ``teeth`` teeth, each with its pitch error (drawn once),
passes the sensor; the controller timestamps each edge to its ``timer`` and reports every
``1 / rate`` the nominal arc between the window's first and last edge over the time between
them — with the nominal radius, as a car knows it; with fewer than two edges in the window
(below about 2 m/s at 48 teeth and 50 Hz), the last period, or the time since the last edge
when that is longer. A speed below ``floor`` (a passive, inductive sensor's signal shrinks
with speed) reads 0.

Figures (``WheelConfig``): 48 teeth and 50 Hz (passenger-car ABS; Bosch, *Automotive
Handbook*, 9th ed., 2014, "Wheel-speed sensors", and *Brakes, Brake Control and Driver
Assistance Systems*, Springer Vieweg 2014); the effective radius off by 0.3-1 % with
pressure, load and wear, and wheel to wheel by about 0.1 % (C. R. Carlson, J. C. Gerdes,
J. D. Powell, "Error sources when land vehicle dead reckoning with differential
wheelspeeds", *Navigation* 51(1), 2004); a passenger tyre's longitudinal slip stiffness
about 15 times its load per unit slip (H. B. Pacejka, *Tire and Vehicle Dynamics*, 3rd ed.,
2012, ch. 1); the rear axle's share of the braking force about 30 % and of the static load
about 40 % on a front-wheel-drive car (T. D. Gillespie, *Fundamentals of Vehicle Dynamics*,
SAE 1992, ch. 3); the floor 0.3 m/s (about 1 km/h).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from ladfn_sumo.sensor.body import GRAVITY, PlanarMotion

SUBSTEPS = 200  # the wheel's angle is integrated at this many points a tick (edges found between them)


class WheelConfig(BaseModel):
    model_config = ConfigDict(extra="forbid")

    enabled: bool = True  # false: no wheel speeds
    rate: float = Field(50.0, gt=0.0)  # [Hz] the controller's reports (ABS ECUs: 50-100 Hz on the bus)
    teeth: int = Field(48, ge=4)  # tone ring teeth (passenger cars: 43-48)
    radius: float = Field(0.31, gt=0.0)  # [m] nominal rolling radius (a 205/55 R16, loaded)
    radius_error: float = Field(0.005, ge=0.0)  # 1 sigma, the car's, drawn once (0.3-1 %: pressure, load, wear)
    wheel_radius_error: float = Field(0.001, ge=0.0)  # 1 sigma, each wheel's besides, drawn once (pressure)
    tooth_error: float = Field(0.002, ge=0.0)  # 1 sigma of a tooth's pitch, drawn once (a guess: no datasheet's)
    timer: float = Field(1e-6, gt=0.0)  # [s] resolution of an edge's timestamp (a controller's input capture)
    floor: float = Field(0.3, ge=0.0)  # [m/s] below it a passive sensor reads 0
    slip_stiffness: float = Field(15.0, gt=0.0)  # longitudinal force per unit slip, in wheel loads
    rear_brake_share: float = Field(0.3, ge=0.0, le=1.0)  # the rear axle's share of the braking force
    rear_load_share: float = Field(0.4, gt=0.0, le=1.0)  # the rear axle's share of the car's weight
    track: float = Field(1.6, gt=0.0)  # [m] between the rear wheels (body.track's car)


@dataclass(frozen=True)
class WheelSpeeds:
    """A tick's wheel-speed reports, as the controller sends them."""

    time: np.ndarray  # (n,) [s] on the run's clock, each report's
    speed: np.ndarray  # (n, 2) [m/s] rear left, rear right: the nominal radius times the measured wheel rate
    track: float  # [m] between the two wheels (known to the estimator)
    radius: float  # [m] the nominal rolling radius the speeds were computed with (a wheel's rate: speed / radius)
    axle: tuple[float, float, float] = (0.0, 0.0, 0.0)  # [m] the rear axle's centre on the ground, LIDAR frame (known)
    teeth: int = 48  # the tone ring's (known: a reading's age at low speed is an edge's period)


class WheelSpeedSensor:
    """The rear axle's two wheel-speed sensors, continuous across ticks (a tooth's edge, the
    window's edges and the wheel's angle carry over)."""

    def __init__(self, config: WheelConfig, rng: np.random.Generator,
                 axle: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> None:
        self.config = c = config
        self.axle = tuple(float(v) for v in axle)  # [m] the rear axle's centre on the ground in the LIDAR frame
        car = rng.normal(0.0, c.radius_error)
        self.radius = c.radius * (1.0 + car + rng.normal(0.0, c.wheel_radius_error, 2))  # [m] each wheel's true one
        pitch = 1.0 + rng.normal(0.0, c.tooth_error, (2, c.teeth))
        edges = np.cumsum(pitch, axis=1)
        self.edges = 2 * math.pi * edges / edges[:, -1:]  # (2, teeth) each edge's angle in a turn, the last at 2 pi
        self.angle = np.zeros(2)  # [rad] each wheel's turned angle since the start
        self.clock = 0.0  # [s] the run's time at the end of the last tick
        self.next_report = 1.0 / c.rate
        self.history: list[np.ndarray] = [np.zeros(0), np.zeros(0)]  # each wheel's recent edge times [s]

    def ground_speed(self, motion: PlanarMotion, tau: np.ndarray) -> np.ndarray:
        """(n, 2) [m/s] the rear wheels' contact points' speed along the car at ``tau`` into the tick."""
        speed = motion.speed_at(tau) * motion.slip_cos_sin(tau)[0]
        turn = 0.5 * self.config.track * motion.yaw_rate_at(tau)
        return np.maximum(np.stack([speed - turn, speed + turn], axis=1), 0.0)

    def slip(self, motion: PlanarMotion) -> float:
        """A rear wheel's longitudinal slip over the tick (< 0: braked, turning slower than it rolls)."""
        c = self.config
        if motion.accel >= 0.0:
            return 0.0
        force = c.rear_brake_share * motion.accel  # [m/s^2 of the car's mass]: the axle's braking
        load = c.rear_load_share * GRAVITY
        return max(force / (c.slip_stiffness * load), -0.2)

    def sample(self, motion: PlanarMotion) -> WheelSpeeds:
        """The reports of the tick that follows the last one, along ``motion``."""
        c = self.config
        duration = motion.duration
        tau = duration * np.arange(SUBSTEPS + 1) / SUBSTEPS
        rate = (1.0 + self.slip(motion)) * self.ground_speed(motion, tau) / self.radius  # [rad/s] (n, 2)
        steps = 0.5 * (rate[1:] + rate[:-1]) * np.diff(tau)[:, None]
        angle = self.angle + np.vstack([np.zeros(2), np.cumsum(steps, axis=0)])  # (n, 2) at each tau
        times = self.clock + tau
        for wheel in range(2):
            new = self._edges(angle[:, wheel], times, wheel)
            self.history[wheel] = np.concatenate([self.history[wheel], new])
        self.angle = angle[-1]
        end = self.clock + duration
        reports = []
        while self.next_report <= end + 1e-9:
            reports.append(self.next_report)
            self.next_report += 1.0 / c.rate
        report_times = np.array(reports)
        speed = np.stack([[self._measure(self.history[w], t) for w in range(2)] for t in report_times]) \
            if reports else np.zeros((0, 2))
        keep = end - 1.0 / c.rate  # a window before the next report, and at least the last two edges
        self.history = [h[min(np.searchsorted(h, keep), max(len(h) - 2, 0)):] for h in self.history]
        self.clock = end
        return WheelSpeeds(report_times, speed, c.track, c.radius, self.axle, c.teeth)

    def _edges(self, angle: np.ndarray, times: np.ndarray, wheel: int) -> np.ndarray:
        """The times [s] the wheel's edges pass the sensor while its angle goes through ``angle``,
        each to the timer's resolution."""
        turns_first, turns_last = math.floor(angle[0] / (2 * math.pi)), math.floor(angle[-1] / (2 * math.pi))
        ring = self.edges[wheel]
        crossings = np.concatenate([2 * math.pi * k + ring for k in range(turns_first, turns_last + 1)])
        crossings = crossings[(crossings > angle[0]) & (crossings <= angle[-1])]
        if not len(crossings):
            return np.zeros(0)
        moving = np.concatenate([[True], np.diff(angle) > 0.0])  # interp needs increasing angles: drop standstill
        found = np.interp(crossings, angle[moving], times[moving])
        return np.floor(found / self.config.timer) * self.config.timer

    def _measure(self, edges: np.ndarray, at: float) -> float:
        """The controller's speed at ``at``: the edges in the window before it; with fewer than
        two there, the last edges' period, or the time since the last edge if that is longer
        (the reading falls when the edges stop)."""
        c = self.config
        pitch = 2 * math.pi / c.teeth * c.radius  # [m] an edge's arc, the nominal ring and radius
        past = edges[edges <= at]
        if len(past) < 2:
            return 0.0
        inside = past[past > at - 1.0 / c.rate]
        if len(inside) >= 2 and inside[-1] > inside[0]:
            speed = (len(inside) - 1) * pitch / (inside[-1] - inside[0])
        else:
            speed = pitch / max(past[-1] - past[-2], at - past[-1], c.timer)
        return speed if speed >= c.floor else 0.0
