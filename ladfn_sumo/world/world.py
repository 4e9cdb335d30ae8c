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
from pydantic import BaseModel, ConfigDict, Field

from ladfn_sumo.simulation.vehicles import VehicleBox
from ladfn_sumo.world.casting import make_caster
from ladfn_sumo.world.labels import Label
from ladfn_sumo.world.static import StaticScene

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
        self._boxes = np.zeros((0, 7))  # cx, cy, cz, yaw, half length, half width, half height
        self._box_actor = np.zeros(0, dtype=np.int32)
        self.actor_ids: tuple[str, ...] = ()

    def set_vehicles(self, vehicles: Sequence[VehicleBox]) -> None:
        """The traffic of this tick; replaces the previous tick's."""
        rows, owners = [], []
        for index, vehicle in enumerate(vehicles):
            for row in vehicle_parts(vehicle):
                rows.append(row)
                owners.append(index)
        self._boxes = np.asarray(rows, dtype=float).reshape(-1, 7)
        self._box_actor = np.asarray(owners, dtype=np.int32)
        self.actor_ids = tuple(v.id for v in vehicles)

    def cast(self, origins: np.ndarray, directions: np.ndarray, max_range: float) -> Hits:
        """First hits within ``max_range`` of unit-direction rays from world-frame origins."""
        distance, face = self._caster.cast(origins - self.origin, directions)
        label = np.where(face >= 0, self.scene.labels[np.maximum(face, 0)], Label.NONE).astype(np.uint8)
        actor = np.full(len(distance), -1, dtype=np.int32)
        near = self._boxes_near(origins, max_range)
        if len(near):
            t, box = _ray_boxes(origins, directions, self._boxes[near])
            closer = t < distance
            distance = np.where(closer, t, distance)
            label[closer] = Label.VEHICLE
            actor[closer] = self._box_actor[near][box[closer]]
        beyond = distance > max_range
        distance[beyond], label[beyond], actor[beyond] = np.inf, Label.NONE, -1
        return Hits(distance, label, actor, self.actor_ids)

    def _boxes_near(self, origins: np.ndarray, max_range: float) -> np.ndarray:
        if not len(self._boxes):
            return np.zeros(0, dtype=int)
        low, high = origins[:, :2].min(axis=0), origins[:, :2].max(axis=0)
        centre, spread = 0.5 * (low + high), 0.5 * float(np.linalg.norm(high - low))
        reach = max_range + spread + np.linalg.norm(self._boxes[:, 4:6], axis=1)
        return np.flatnonzero(np.linalg.norm(self._boxes[:, :2] - centre, axis=1) < reach)


def vehicle_parts(v: VehicleBox) -> list[tuple[float, ...]]:
    """Boxes (cx, cy, cz, yaw, half extents) making up a vehicle."""
    c, s = np.cos(v.yaw), np.sin(v.yaw)
    hl, hw = 0.5 * v.length, 0.5 * v.width
    if v.height > TALL_VEHICLE:
        zc = 0.5 * (CLEARANCE + v.height)
        return [(v.x, v.y, zc, v.yaw, hl, hw, 0.5 * (v.height - CLEARANCE))]
    belt = CLEARANCE + 0.45 * (v.height - CLEARANCE)  # [m] where the cabin starts
    body = (v.x, v.y, 0.5 * (CLEARANCE + belt), v.yaw, hl, hw, 0.5 * (belt - CLEARANCE))
    back = -0.08 * v.length  # cabins sit behind the middle
    cabin = (v.x + back * c, v.y + back * s, 0.5 * (belt + v.height), v.yaw, 0.28 * v.length, 0.9 * hw, 0.5 * (v.height - belt))
    return [body, cabin]


def _ray_boxes(origins: np.ndarray, directions: np.ndarray, boxes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Nearest entry distance over oriented boxes (slab method) and which box; inf: none.

    Each box first culls the rays that miss its bounding sphere, so the slab test runs
    only on the few rays that pass near a vehicle."""
    best = np.full(len(origins), np.inf)
    which = np.zeros(len(origins), dtype=np.int64)
    o_dot_d = np.einsum("ij,ij->i", origins, directions)
    o_dot_o = np.einsum("ij,ij->i", origins, origins)
    for k, (cx, cy, cz, yaw, *half) in enumerate(boxes):
        centre = np.array([cx, cy, cz])
        along = directions @ centre - o_dot_d  # ray parameter closest to the centre
        dist2 = o_dot_o - 2.0 * (origins @ centre) + centre @ centre
        reach2 = float(np.dot(half, half))
        near = np.flatnonzero((dist2 - along**2 < reach2) & (along > -np.sqrt(reach2)))
        if not len(near):
            continue
        t = _slab(origins[near] - centre, directions[near], yaw, np.asarray(half))
        closer = t < best[near]
        best[near[closer]], which[near[closer]] = t[closer], k
    return best, which


def _slab(rel: np.ndarray, directions: np.ndarray, yaw: float, half: np.ndarray) -> np.ndarray:
    c, s = np.cos(yaw), np.sin(yaw)
    rotate = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])  # box frame <- world
    o, d = rel @ rotate, directions @ rotate
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = 1.0 / d
        t1, t2 = (-half - o) * inv, (half - o) * inv
    t_near = np.nanmax(np.minimum(t1, t2), axis=1)
    t_far = np.nanmin(np.maximum(t1, t2), axis=1)
    return np.where((t_far >= t_near) & (t_near > 0.0), t_near, np.inf)
