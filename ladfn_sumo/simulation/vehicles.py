"""Vehicle boxes and the conversion between SUMO's and our conventions.

SUMO reports a vehicle's *front bumper* position and a navigational angle (degrees,
0 = north, clockwise). We use the box centre and an ENU yaw (radians, 0 = east,
counter-clockwise): yaw = radians(90 - angle), centre = front - length/2 * heading.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

# The shipped scenes' vehicle types, one table for the scenario writer and the planner's
# MDP: SUMO vClass, length, width, height [m].
SIZES = {"car": ("passenger", 4.5, 1.8, 1.5), "van": ("delivery", 5.8, 2.1, 2.6)}
EGO_SIZE = ("passenger", 4.6, 1.9, 1.5)  # the ego's vType ``ego_car``


@dataclass(frozen=True)
class VehicleBox:
    """One vehicle at one tick, in the world frame."""

    id: str
    x: float  # box centre [m]
    y: float  # box centre [m]
    yaw: float  # heading, ENU [rad]
    length: float  # [m]
    width: float  # [m]
    height: float  # [m]
    speed: float  # [m/s]


def yaw_from_sumo_angle(angle_deg: float) -> float:
    """ENU yaw [rad] in (-pi, pi] from SUMO's navigational angle [deg]."""
    return wrap_angle(math.radians(90.0 - angle_deg))


def sumo_angle_from_yaw(yaw: float) -> float:
    """SUMO's navigational angle [deg] in [0, 360) from an ENU yaw [rad]."""
    return (90.0 - math.degrees(yaw)) % 360.0


def centre_from_front(x: float, y: float, yaw: float, length: float) -> tuple[float, float]:
    return x - 0.5 * length * math.cos(yaw), y - 0.5 * length * math.sin(yaw)


def front_from_centre(x: float, y: float, yaw: float, length: float) -> tuple[float, float]:
    return x + 0.5 * length * math.cos(yaw), y + 0.5 * length * math.sin(yaw)


def wrap_angle(angle: float) -> float:
    """The same angle in (-pi, pi]."""
    wrapped = math.remainder(angle, 2.0 * math.pi)
    return math.pi if wrapped == -math.pi else wrapped
