"""The ego's kinematic bicycle (reference point: the box centre, half the wheelbase
from each axle) and its speed controller."""

from __future__ import annotations

import math
from dataclasses import dataclass

from pydantic import BaseModel, ConfigDict, Field

from ladfn_sumo.sensor.body import PlanarMotion
from ladfn_sumo.simulation.vehicles import wrap_angle


class SpeedConfig(BaseModel):
    model_config = ConfigDict(extra="forbid")

    gain: float = Field(1.0, gt=0.0)  # [1/s] acceleration per m/s of speed error
    max_accel: float = Field(2.5, gt=0.0)  # [m/s^2]
    max_decel: float = Field(5.0, gt=0.0)  # [m/s^2]


def speed_command(config: SpeedConfig, speed: float, target: float) -> float:
    """Acceleration [m/s^2] towards ``target`` [m/s]."""
    return max(-config.max_decel, min(config.max_accel, config.gain * (target - speed)))


@dataclass(frozen=True)
class BicycleState:
    x: float  # [m] box centre
    y: float  # [m]
    yaw: float  # [rad]
    speed: float  # [m/s]
    steer: float = 0.0  # [rad] the road wheels' angle, as the last step left it


def bicycle_step(state: BicycleState, steer: float, accel: float, dt: float, wheelbase: float,
                 steer_rate: float = math.inf) -> BicycleState:
    """Kinematic bicycle, centre-of-gravity form: slip angle beta = atan(tan(delta) / 2).
    ``steer`` is the commanded angle; the wheels turn towards it at most ``steer_rate``
    [rad/s] (a steering actuator: a real car cannot step its wheels, and so its yaw rate).
    Over the step the speed, the heading and the slip change linearly (the path
    ``step_motion`` gives the body and the IMU); the centre moves at the mean speed along the
    step's mean heading plus its mean slip (the midpoint of that path)."""
    steer = state.steer + min(max(steer - state.steer, -steer_rate * dt), steer_rate * dt)
    beta0, beta = _slip(state.steer), _slip(steer)
    speed = max(0.0, state.speed + accel * dt)
    mean = 0.5 * (state.speed + speed)
    turn = mean / (0.5 * wheelbase) * math.sin(beta) * dt
    course = state.yaw + 0.5 * turn + 0.5 * (beta0 + beta)
    return BicycleState(
        x=state.x + mean * math.cos(course) * dt,
        y=state.y + mean * math.sin(course) * dt,
        yaw=wrap_angle(state.yaw + turn),
        speed=speed,
        steer=steer,
    )


def _slip(steer: float) -> float:
    """[rad] the box centre's velocity's angle from the heading at road wheels' angle ``steer``."""
    return math.atan(0.5 * math.tan(steer))


def step_motion(before: BicycleState, after: BicycleState, dt: float) -> PlanarMotion:
    """The car's path over the ``bicycle_step`` that took ``before`` to ``after``: the speed,
    the heading and the slip changing at constant rates (what the sprung body and the IMU
    ride; the slip's change turns the velocity, so the IMU feels it)."""
    return PlanarMotion.between(before.yaw, after.yaw, before.speed, after.speed, _slip(before.steer), dt,
                                slip1=_slip(after.steer))
