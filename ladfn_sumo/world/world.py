"""The world: static BVH (built once) plus this tick's vehicle boxes.

Vehicles are a few oriented boxes each, intersected analytically (slab method) every
tick: the static BVH is never rebuilt. A car is a body and a narrower cabin; a vehicle
taller than 2.2 m (van, truck, bus) is one box. Pass the traffic only: the sensor does
not see the car it is mounted on.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, Sequence

import numpy as np
from numba import njit
from pydantic import BaseModel, ConfigDict, Field

from ladfn_sumo.simulation.vehicles import VehicleBox
from ladfn_sumo.world.casting import make_caster
from ladfn_sumo.world.labels import Label
from ladfn_sumo.world.parts import StaticScene

VEHICLE = np.uint8(Label.VEHICLE)
TALL_VEHICLE = 2.2  # [m] above this a vehicle is a single box
CLEARANCE = 0.25  # [m] ground clearance of the body


class CastingConfig(BaseModel):
    model_config = ConfigDict(extra="forbid")

    engine: Literal["open3d", "embree"] = "open3d"  # measured: tools/bench_lidar.py
    threads: int = Field(0, ge=0)  # 0: all cores (open3d only)


@dataclass(frozen=True)
class Hits:
    """First hit of each ray."""

    distance: np.ndarray  # (n,) [m], inf where nothing was hit
    label: np.ndarray  # (n,) uint8 Label
    actor: np.ndarray  # (n,) int32: index into ``actor_ids``, -1 for static/none
    actor_ids: tuple[str, ...]


class World:
    def __init__(self, scene: StaticScene, casting: CastingConfig | None = None) -> None:
        casting = casting or CastingConfig()
        self.scene = scene
        # Cast in a local frame at the world's corner: float32 stays precise on big maps.
        self.origin = scene.vertices.min(axis=0)
        self._caster = make_caster(casting.engine, scene.vertices - self.origin, scene.faces, casting.threads)
        self._boxes = np.zeros((0, 8))  # cx, cy, cz, cos yaw, sin yaw, half length, half width, half height
        self._first_box = np.zeros(1, dtype=np.int64)  # vehicle i owns boxes first_box[i]:first_box[i + 1]
        self._hulls = np.zeros((0, 8))  # one box around each vehicle's parts, as the boxes
        self.actor_ids: tuple[str, ...] = ()

    def set_vehicles(self, vehicles: Sequence[VehicleBox]) -> None:
        """The traffic of this tick; replaces the previous tick's."""
        rows, owners = [], []
        for index, vehicle in enumerate(vehicles):
            for row in vehicle_parts(vehicle):
                rows.append(row)
                owners.append(index)
        parts = np.asarray(rows, dtype=float).reshape(-1, 7)
        self._boxes = np.column_stack([parts[:, :3], np.cos(parts[:, 3]), np.sin(parts[:, 3]), parts[:, 4:]])
        self._first_box = np.searchsorted(np.asarray(owners, dtype=np.int64), np.arange(len(vehicles) + 1))
        self.actor_ids = tuple(v.id for v in vehicles)
        # A box around each vehicle's parts (mirrors stand 0.22 m out) culls rays before the parts do.
        self._hulls = np.array([(v.x, v.y, 0.5 * v.height, np.cos(v.yaw), np.sin(v.yaw), 0.5 * v.length,
                                 0.5 * v.width + 0.25, 0.5 * v.height) for v in vehicles]).reshape(-1, 8)

    def cast(self, origins: np.ndarray, directions: np.ndarray, max_range: float) -> Hits:
        """First hits within ``max_range`` of unit-direction rays from world-frame origins."""
        distance, face = self._caster.cast(origins - self.origin, directions)
        label = np.full(len(distance), Label.NONE, dtype=np.uint8)
        actor = np.full(len(distance), -1, dtype=np.int32)
        _finish_hits(origins, directions, max_range, distance, face, self.scene.labels, self._hulls, self._boxes,
                     self._first_box, label, actor)
        return Hits(distance, label, actor, self.actor_ids)


@njit(cache=True)
def _finish_hits(origins, directions, max_range, distance, face, labels, hulls, boxes, first_box, label, actor):
    """Static labels of the hit triangles, then each ray against the vehicles within
    reach: the box around a vehicle culls the rays (and those whose static hit is nearer),
    the slab method intersects the oriented boxes of its parts; a nearer vehicle hit
    replaces the static one. Hits beyond ``max_range`` become misses."""
    low, high = np.full(2, np.inf), np.full(2, -np.inf)
    for i in range(len(origins)):
        for a in range(2):
            low[a], high[a] = min(low[a], origins[i, a]), max(high[a], origins[i, a])
    near = np.zeros(len(hulls), dtype=np.int64)
    count = 0
    for v in range(len(hulls)):  # vehicles the sweep can reach at all
        gap = 0.0
        for a in range(2):
            gap += max(low[a] - hulls[v, a], hulls[v, a] - high[a], 0.0) ** 2
        if np.sqrt(gap) < max_range + hulls[v, 5] + hulls[v, 6]:
            near[count] = v
            count += 1
    for i in range(len(distance)):
        if face[i] >= 0:
            label[i] = labels[face[i]]
        ox, oy, oz = origins[i, 0], origins[i, 1], origins[i, 2]
        dx, dy, dz = directions[i, 0], directions[i, 1], directions[i, 2]
        for n in range(count):
            v = near[n]
            if _slab(ox, oy, oz, dx, dy, dz, hulls[v]) >= distance[i]:
                continue
            for b in range(first_box[v], first_box[v + 1]):
                t = _slab(ox, oy, oz, dx, dy, dz, boxes[b])
                if t < distance[i]:
                    distance[i] = t
                    label[i] = VEHICLE
                    actor[i] = v
        if not distance[i] <= max_range:
            distance[i] = np.inf
            label[i] = 0
            actor[i] = -1


@njit(cache=True, inline="always")
def _slab(ox, oy, oz, dx, dy, dz, box):
    """Entry distance of a ray into an oriented box (cx, cy, cz, cos yaw, sin yaw, half
    extents); inf when it misses or starts inside."""
    c, s = box[3], box[4]
    px, py, pz = ox - box[0], oy - box[1], oz - box[2]
    o = (c * px + s * py, -s * px + c * py, pz)  # the box frame
    d = (c * dx + s * dy, -s * dx + c * dy, dz)
    near, far = -np.inf, np.inf
    for a in range(3):
        half = box[5 + a]
        if d[a] == 0.0:
            if abs(o[a]) > half:
                return np.inf
            continue
        t1, t2 = (-half - o[a]) / d[a], (half - o[a]) / d[a]
        near, far = max(near, min(t1, t2)), min(far, max(t1, t2))
    return near if far >= near and near > 0.0 else np.inf


def vehicle_parts(v: VehicleBox) -> list[tuple[float, ...]]:
    """Boxes (cx, cy, cz, yaw, half extents) making up a vehicle in the world.

    Not one box: a LIDAR sees wheels, mirrors, bumpers, window pillars and the cabin's
    inside through the glass, and these move with the vehicle. A vehicle beside the ego
    at its speed is then textured structure that looks static to the sensor, which is
    what misleads LIDAR odometry in traffic."""
    c, s = np.cos(v.yaw), np.sin(v.yaw)
    out = []
    for lx, ly, lz, hx, hy, hz in _local_parts(v.length, v.width, v.height):
        out.append((v.x + c * lx - s * ly, v.y + s * lx + c * ly, lz, v.yaw, hx, hy, hz))
    return out


def _local_parts(length: float, width: float, height: float) -> list[tuple[float, ...]]:
    """(x, y, z centre, half x, half y, half z) in the vehicle frame (x forward, y left)."""
    hl, hw = 0.5 * length, 0.5 * width
    wheel_x, wheel_r = hl - min(0.9, 0.2 * length), 0.33
    parts = [(sx * wheel_x, sy * (hw - 0.12), wheel_r, wheel_r, 0.13, wheel_r) for sx in (1, -1) for sy in (1, -1)]
    parts += [(sx * (hl - 0.05), 0.0, 0.45, 0.07, hw - 0.05, 0.12) for sx in (1, -1)]  # bumpers
    if height > TALL_VEHICLE:  # van, truck, bus: a cargo box behind a lower cab
        cab = min(1.2, 0.25 * length)
        box_len = length - cab
        parts.append((-hl + 0.5 * box_len, 0.0, 0.5 * (CLEARANCE + height), 0.5 * box_len, hw,
                      0.5 * (height - CLEARANCE)))
        cab_top = height - 0.45
        parts.append((hl - 0.5 * cab, 0.0, 0.5 * (CLEARANCE + cab_top), 0.5 * cab, hw - 0.03,
                      0.5 * (cab_top - CLEARANCE)))
        mirror_x, mirror_z = hl - cab, cab_top - 0.4
        for k in (0.25, 0.5, 0.75):  # side seams and rails of the cargo box
            for sy in (1, -1):
                parts.append((-hl + k * box_len, sy * (hw + 0.02), 0.55 * height, 0.05, 0.03, 0.3 * height))
    else:  # car: body below the belt line, cabin of pillars and roof over a seat block
        belt = CLEARANCE + 0.42 * (height - CLEARANCE)
        parts.append((0.0, 0.0, 0.5 * (CLEARANCE + belt), hl, hw, 0.5 * (belt - CLEARANCE)))
        front, rear = 0.2 * length, -0.35 * length
        for x in (front, 0.5 * (front + rear), rear):  # A, B and C pillars
            parts.append((x, 0.0, 0.5 * (belt + height - 0.08), 0.07, hw - 0.1, 0.5 * (height - 0.08 - belt)))
        parts.append((0.5 * (front + rear), 0.0, height - 0.04, 0.5 * (front - rear), hw - 0.1, 0.04))  # roof
        parts.append((0.5 * (front + rear), 0.0, belt + 0.25, 0.4 * (front - rear), hw - 0.3, 0.25))  # seats
        mirror_x, mirror_z = front, belt + 0.1
    parts += [(mirror_x, sy * (hw + 0.12), mirror_z, 0.08, 0.1, 0.07) for sy in (1, -1)]
    return parts
