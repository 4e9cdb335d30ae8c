"""Road geometry read from a SUMO network, and the route's Frenet frame (the RL frame).

The RL frame of ``DESIGN.md``: X = arc length along the road's centre line (midway
between the outer borders of the route's drivable lanes), Y = signed lateral offset,
left positive. On a straight road this is exactly the paper's frame.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import shapely
import shapely.prepared
import sumolib
from numba import njit
from shapely.geometry import Point, Polygon

from ladfn_sumo.errors import ScenarioError
from ladfn_sumo.geometry import Polyline


@dataclass(frozen=True)
class LaneGeometry:
    id: str
    edge_id: str
    index: int  # 0 = rightmost
    shape: np.ndarray  # (n, 2) centre line [m]
    width: float  # [m]
    drivable: bool  # cars may use it (False: sidewalks, bike lanes)


@dataclass(frozen=True)
class Connection:
    """A way through a junction from a lane of one edge to a lane of the next."""

    from_edge: str
    to_edge: str
    from_index: int  # lane indices, 0 = rightmost
    to_index: int
    via: np.ndarray  # (n, 2) centre line of its internal lane(s) through the junction, entry to exit
    width: float  # [m] of the internal lane
    junction: str  # the node's id
    tls: str | None  # the traffic light that guards it (None: unsignalled)
    link: int  # its index in the traffic light's state string (-1: none)
    direction: str  # SUMO's: s straight, r right, l left, t turn, R/L partly


@dataclass(frozen=True)
class RoadNetwork:
    lanes: tuple[LaneGeometry, ...]
    junctions: tuple[np.ndarray, ...]  # (n, 2) outline of each junction area
    bounds: tuple[float, float, float, float]  # xmin, ymin, xmax, ymax [m]
    connections: tuple[Connection, ...] = ()  # between car lanes
    junction_shapes: dict[str, np.ndarray] = field(default_factory=dict)  # node id -> (n, 2) outline

    def edge_lanes(self, edge_id: str) -> list[LaneGeometry]:
        return sorted((l for l in self.lanes if l.edge_id == edge_id), key=lambda l: l.index)

    def between(self, from_edge: str, to_edge: str) -> list[Connection]:
        """The connections from ``from_edge`` to ``to_edge``, rightmost lane first."""
        return sorted((c for c in self.connections if c.from_edge == from_edge and c.to_edge == to_edge),
                      key=lambda c: (c.from_index, c.to_index))


def load_network(path) -> RoadNetwork:
    try:
        net = sumolib.net.readNet(str(path), withInternal=True)
    except Exception as err:  # sumolib raises whatever its parser raises
        raise ScenarioError(path, f"could not be read as a SUMO network ({err})") from None
    lanes = tuple(
        LaneGeometry(
            id=lane.getID(),
            edge_id=edge.getID(),
            index=lane.getIndex(),
            shape=np.asarray(lane.getShape(), dtype=float)[:, :2],
            width=lane.getWidth(),
            drivable=lane.allows("passenger"),
        )
        for edge in net.getEdges(withInternal=False)
        for lane in edge.getLanes()
    )
    junctions = tuple(
        np.asarray(node.getShape(), dtype=float)[:, :2]
        for node in net.getNodes()
        if len(node.getShape()) >= 3
    )
    xmin, ymin, xmax, ymax = net.getBoundary()
    shapes = {node.getID(): np.asarray(node.getShape(), dtype=float)[:, :2]
              for node in net.getNodes() if len(node.getShape()) >= 3}
    return RoadNetwork(lanes, junctions, (xmin, ymin, xmax, ymax), _connections(net), shapes)


def _connections(net) -> tuple[Connection, ...]:
    out = []
    for edge in net.getEdges(withInternal=False):
        for lane in edge.getLanes():
            if not lane.allows("passenger"):
                continue
            for link in lane.getOutgoing():
                to = link.getToLane()
                if to.getEdge().isSpecial() or not to.allows("passenger"):
                    continue
                via, width = [], to.getWidth()
                lane_id = link.getViaLaneID()
                while lane_id:  # an internal lane may continue in another (an internal junction)
                    internal = net.getLane(lane_id)
                    via += [p[:2] for p in internal.getShape()]
                    width = internal.getWidth()
                    nexts = [c.getViaLaneID() or "" for c in internal.getOutgoing()]
                    lane_id = next((n for n in nexts if n), "")
                out.append(Connection(edge.getID(), to.getEdge().getID(), lane.getIndex(), to.getIndex(),
                                      np.asarray(via, dtype=float).reshape(-1, 2), width, link.getJunction().getID(),
                                      link.getTLSID() or None, link.getTLLinkIndex(), link.getDirection()))
    return tuple(out)


@dataclass(frozen=True)
class RoadSection:
    """The part of the route frame covered by one edge, or by the way through a junction."""

    edge_id: str  # the edge's id; a junction's: its node's id
    s0: float  # [m] start along the centre line
    s1: float  # [m] end
    edge_left: float  # Y of the left border of the drivable road [m]
    edge_right: float  # Y of the right border [m] (negative)
    lane_centres: tuple[float, ...]  # Y of each drivable lane centre, rightmost first [m] (a junction's: of each way)
    junction: bool = False  # the route's way through a junction (its internal lanes)
    connections: tuple[Connection, ...] = ()  # a junction's: the ways from the edge before to the edge after


class RouteFrame:
    """Frenet frame of a route: world (x, y) <-> (X along the centre line, Y lateral)."""

    def __init__(self, centre: np.ndarray, sections: tuple[RoadSection, ...],
                 junctions: tuple[np.ndarray, ...] = ()) -> None:
        self.line = Polyline(centre)
        self.sections = sections
        self.junctions = tuple(Polygon(j).buffer(0) for j in junctions)  # the areas the route crosses
        self._junctions = shapely.prepared.prep(shapely.union_all(self.junctions)) if junctions else None

    @property
    def points(self) -> np.ndarray:
        return self.line.points

    @property
    def length(self) -> float:  # [m]
        return self.line.length

    def to_frenet(self, xy: np.ndarray) -> np.ndarray:
        """(n, 2) world points -> (n, 2) of (X, Y); beyond the ends the end segments extend."""
        xy = np.ascontiguousarray(np.atleast_2d(np.asarray(xy, dtype=float)))
        line = self.line
        return _to_frenet(xy, line.points, line.seg_dir, line.seg_len, line.s)

    def to_world(self, frenet: np.ndarray) -> np.ndarray:
        """(n, 2) of (X, Y) -> (n, 2) world points."""
        frenet = np.atleast_2d(np.asarray(frenet, dtype=float))
        return self.line.at(frenet[:, 0], frenet[:, 1])

    def heading(self, s: np.ndarray | float) -> np.ndarray:
        """Yaw of the centre line [rad] at arc length s."""
        d = self.line.seg_dir[self.line.segment(np.atleast_1d(s))]
        return np.arctan2(d[:, 1], d[:, 0])

    def section(self, s: float) -> RoadSection:
        for section in self.sections:
            if s < section.s1:
                return section
        return self.sections[-1]

    def in_junction(self, x: float, y: float) -> bool:
        """Whether (x, y) lies in the area of a junction the route crosses."""
        return self._junctions is not None and self._junctions.contains(Point(x, y))


def route_frame(network: RoadNetwork, route: tuple[str, ...], source) -> RouteFrame:
    """The RL frame along a route's edges and, between them, its ways through the junctions
    (their internal lanes), so that X and Y run on continuously through an intersection."""
    pieces, sections, s0, crossed = [], [], 0.0, []
    for k, edge_id in enumerate(route):
        lanes = [lane for lane in network.edge_lanes(edge_id) if lane.drivable]
        if not lanes:
            raise ScenarioError(source, f"edge {edge_id!r} of the ego's route has no car lane")
        centre = _edge_centre(lanes[0], lanes[-1])
        if k:
            ways = network.between(route[k - 1], edge_id)
            if not ways:
                raise ScenarioError(source, f"the ego's route goes from edge {route[k - 1]!r} to {edge_id!r}, but no "
                                    "car lane of the one leads to the other; route it through connected edges")
            if len(ways[0].via) >= 2:
                through = _junction_centre(ways, pieces[-1][-1], centre[0])
                length = float(np.sum(np.linalg.norm(np.diff(through, axis=0), axis=1)))
                sections.append(_junction_section(ways, through, s0, s0 + length))
                pieces.append(through[1:])
                s0 += length
                crossed.append(network.junction_shapes.get(ways[0].junction))
        gap = float(np.linalg.norm(pieces[-1][-1] - centre[0])) if pieces else 0.0  # none after a junction's way
        start = s0 + gap
        length = float(np.sum(np.linalg.norm(np.diff(centre, axis=0), axis=1)))
        sections.append(_section(edge_id, lanes, start, start + length))
        pieces.append(centre[1:] if pieces and gap < 1e-6 else centre)
        s0 = start + length
    return RouteFrame(np.vstack(pieces), tuple(sections), tuple(j for j in crossed if j is not None))


def _junction_centre(ways: list[Connection], entry: np.ndarray, exit_: np.ndarray) -> np.ndarray:
    """The way's centre line through the junction: midway between its rightmost and leftmost
    internal lanes, bent at its ends onto the edges' centre lines (``entry``, ``exit_``)."""
    n = max(len(ways[0].via), len(ways[-1].via), 8)
    mid = 0.5 * (_resample(ways[0].via, n) + _resample(ways[-1].via, n))
    along = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(mid, axis=0), axis=1))]
    u = (along / along[-1])[:, None] if along[-1] > 0 else np.linspace(0.0, 1.0, n)[:, None]
    return mid + (1.0 - u) * (entry - mid[0]) + u * (exit_ - mid[-1])


def _junction_section(ways: list[Connection], centre: np.ndarray, s0: float, s1: float) -> RoadSection:
    """Lanes and borders of a way through a junction at its middle: each internal lane's
    offset from the centre line there."""
    k = len(centre) // 2
    tangent = centre[min(k + 1, len(centre) - 1)] - centre[max(k - 1, 0)]
    normal = np.array([-tangent[1], tangent[0]]) / max(np.linalg.norm(tangent), 1e-9)
    offsets = [float((_resample(w.via, len(centre))[k] - centre[k]) @ normal) for w in ways]  # one a way
    half = 0.5 * max(w.width for w in ways)
    return RoadSection(ways[0].junction, s0, s1, max(offsets) + half, min(offsets) - half, tuple(offsets), True,
                       tuple(ways))


def _section(edge_id: str, lanes: list[LaneGeometry], s0: float, s1: float) -> RoadSection:
    total = sum(lane.width for lane in lanes)
    right = -0.5 * total
    offsets = right + np.cumsum([0.0] + [lane.width for lane in lanes[:-1]])
    centres = tuple(float(o + 0.5 * lane.width) for o, lane in zip(offsets, lanes))
    return RoadSection(edge_id, s0, s1, 0.5 * total, right, centres)


def _edge_centre(rightmost: LaneGeometry, leftmost: LaneGeometry) -> np.ndarray:
    """Midline between the right border of the rightmost and the left border of the
    leftmost lane: the mean of their centre lines, shifted for unequal widths."""
    n = max(len(rightmost.shape), len(leftmost.shape))
    a, b = _resample(rightmost.shape, n), _resample(leftmost.shape, n)
    mid = 0.5 * (a + b)
    shift = 0.25 * (leftmost.width - rightmost.width)
    if abs(shift) > 1e-9:
        mid = mid + shift * _left_normals(mid)
    return mid


def _resample(shape: np.ndarray, n: int) -> np.ndarray:
    if len(shape) == n:
        return shape
    s = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(shape, axis=0), axis=1))]
    target = np.linspace(0.0, s[-1], n)
    return np.column_stack([np.interp(target, s, shape[:, 0]), np.interp(target, s, shape[:, 1])])


def _left_normals(line: np.ndarray) -> np.ndarray:
    tangent = np.gradient(line, axis=0)
    tangent /= np.linalg.norm(tangent, axis=1, keepdims=True)
    return np.column_stack([-tangent[:, 1], tangent[:, 0]])


@njit(cache=True)
def _to_frenet(xy, points, seg_dir, seg_len, s):  # pragma: no cover - compiled
    """Each point's nearest segment (the first of equals) and its (X, Y) on it; one pass,
    no (n, segments) temporaries (the y_c of a sweep's edges took 3 ms a tick on a curve)."""
    m = len(seg_len)
    out = np.empty((len(xy), 2))
    for i in range(len(xy)):
        best, best_dist, best_t = 0, np.inf, 0.0
        for j in range(m):
            rx, ry = xy[i, 0] - points[j, 0], xy[i, 1] - points[j, 1]
            along = rx * seg_dir[j, 0] + ry * seg_dir[j, 1]
            if m == 1:
                t = along  # one segment: a line
            elif j == 0:
                t = min(along, seg_len[0])  # extends before the start
            elif j == m - 1:
                t = max(along, 0.0)  # and after the end
            else:
                t = min(max(along, 0.0), seg_len[j])
            fx = xy[i, 0] - (points[j, 0] + t * seg_dir[j, 0])
            fy = xy[i, 1] - (points[j, 1] + t * seg_dir[j, 1])
            dist = np.sqrt(fx * fx + fy * fy)
            if dist < best_dist:
                best, best_dist, best_t = j, dist, t
        rx, ry = xy[i, 0] - points[best, 0], xy[i, 1] - points[best, 1]
        out[i, 0] = s[best] + best_t
        out[i, 1] = seg_dir[best, 0] * ry - seg_dir[best, 1] * rx
    return out
