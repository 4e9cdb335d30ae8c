"""Writing a scenario for any SUMO network: the ego's route, its start, and traffic.

The ego's route is sumolib's shortest path between two edges, or the straightest way on
from a start edge for a given length (at each junction the outgoing edge that turns
least). Traffic comes from short specs relative to the ego — ``TYPE:LANE:GAP:SPEED``,
e.g. ``van:left:+6:8`` (a van one lane left of the ego, its front 6 m ahead of the
ego's, at most 8 m/s) — or is drawn at random from a seed. Every vehicle drives the
ego's route, starts from rest with it (a LIDAR odometry must start at rest) and keeps
its speed exactly (``speedDev="0"``); SUMO drives it.
"""

from __future__ import annotations

import math
import os
import xml.sax.saxutils as saxutils
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import sumolib

from ladfn_sumo.errors import LadfnError
from ladfn_sumo.simulation.vehicles import EGO_SIZE, SIZES

GOAL_MARGIN = 40.0  # [m] of route beyond the goal (run.goal_margin)
DEPART = 10.0  # [m] the ego's front along its first edge, unless traffic behind it needs more
TYPES = {kind: f'vClass="{c}" length="{l:g}" width="{w:g}" height="{h:g}"' for kind, (c, l, w, h) in SIZES.items()}
LENGTHS = {kind: size[1] for kind, size in SIZES.items()}
EGO_TYPE = '<vType id="ego_car" vClass="{}" length="{:g}" width="{:g}" height="{:g}" maxSpeed="20"/>'.format(*EGO_SIZE)
LANE_WORDS = {"same": 0, "left": 1, "right": -1}


class AuthoringError(LadfnError):
    """A route, lane or traffic spec that cannot be built on this network."""


@dataclass(frozen=True)
class Traffic:
    type: str  # car, van
    lane: int  # lanes left of the ego's (negative: right)
    gap: float  # [m] its front ahead of the ego's front (negative: behind)
    speed: float  # [m/s] the most it drives
    keep_right: float | None = None  # SUMO's lcKeepRight and lcSpeedGain for it (None: SUMO's defaults, 1)

    @staticmethod
    def parse(spec: str) -> "Traffic":
        parts = spec.split(":")
        if len(parts) != 4:
            raise AuthoringError(f"--traffic {spec!r}: write TYPE:LANE:GAP:SPEED, e.g. van:left:+6:8")
        kind, lane, gap, speed = parts
        if kind not in TYPES:
            raise AuthoringError(f"--traffic {spec!r}: type {kind!r} is not one of {', '.join(TYPES)}")
        try:
            offset = LANE_WORDS[lane] if lane in LANE_WORDS else int(lane)
            gap_m, speed_ms = float(gap), float(speed)
        except ValueError:
            raise AuthoringError(f"--traffic {spec!r}: LANE is left, right, same or a signed lane count; "
                                 "GAP and SPEED are numbers (m, m/s)") from None
        if not 0.0 < speed_ms <= 40.0:
            raise AuthoringError(f"--traffic {spec!r}: speed {speed_ms:g} m/s is not in (0, 40]")
        return Traffic(kind, offset, gap_m, speed_ms)


@dataclass(frozen=True)
class Placed:
    """A vehicle that starts on a given edge of its route (not the ego's first)."""

    type: str
    route: tuple[str, ...]  # edge ids, its first where it starts
    lane: int
    position: float  # [m] its front along its first edge
    speed: float  # [m/s] the most it drives
    depart: float = 0.0  # [s]


def spread_traffic(count: int, seed: int, route: list, ego_depart: float) -> list[Placed]:
    """``count`` cars and vans at 5-11 m/s along the ego's route (any of its edges, any car
    lane, in proportion to the edges' lengths), driving it on from there; none within 8 m
    of another in its lane, nor of the ego."""
    rng = np.random.default_rng(seed)
    lengths = np.array([e.getLength() for e in route])
    placed: list[Placed] = []
    for _ in range(200 * max(count, 1)):
        if len(placed) == count:
            break
        k = int(rng.choice(len(route), p=lengths / lengths.sum()))
        edge, kind = route[k], str(rng.choice(list(TYPES)))
        lane = int(rng.choice(car_lanes(edge)))
        position = round(float(rng.uniform(LENGTHS[kind] + 1.0, max(edge.getLength() - 1.0, LENGTHS[kind] + 1.5))), 1)
        speed = round(float(rng.uniform(5.0, 11.0)), 1)
        taken = [(0, route[0].getID(), ego_depart)] + [(p.lane, p.route[0], p.position) for p in placed]
        if all(lane != tl or edge.getID() != te or abs(position - tp) >= 8.0 for tl, te, tp in taken):
            placed.append(Placed(kind, tuple(e.getID() for e in route[k:]), lane, position, speed))
    if len(placed) < count:
        raise AuthoringError(f"--random-traffic {count}: only {len(placed)} vehicles fit along the ego's route")
    return placed


def crossing_traffic(count: int, seed: int, route: list) -> list[Placed]:
    """``count`` cars and vans through the junctions of the ego's route on other ways: from
    an edge that is not the ego's into one that is not either, departing at the start of
    their first edge within the first 40 s."""
    rng = np.random.default_rng([seed, 1])
    ours = {e.getID() for e in route}
    ways = []
    for a in route[:-1]:
        node = a.getToNode()
        for into in node.getIncoming():
            for out in into.getOutgoing():
                cars = into.allows("passenger") and out.allows("passenger")
                if into.getID() in ours or out.getID() in ours or not cars:
                    continue
                if into.getFromNode() == out.getToNode():
                    continue  # a U-turn
                ways.append((into, out))
    if count and not ways:
        raise AuthoringError(f"--cross-traffic {count}: the ego's route crosses no junction with other ways through it")
    out_list = []
    for k in range(count):
        into, out = ways[int(rng.integers(len(ways)))]
        kind = str(rng.choice(list(TYPES)))
        lanes = [lane.getIndex() for lane in into.getLanes() if lane.allows("passenger")
                 and any(c.getToLane().getEdge() == out for c in lane.getOutgoing())]
        out_list.append(Placed(kind, (into.getID(), out.getID()), int(rng.choice(lanes or car_lanes(into))),
                               LENGTHS[kind] + 0.5, round(float(rng.uniform(6.0, 11.0)), 1),
                               round(float(rng.uniform(0.0, 40.0)), 1)))
    return out_list


def random_traffic(count: int, seed: int, lanes: int, ego_lane: int) -> list[Traffic]:
    """``count`` vehicles on the start edge's ``lanes`` within 40 m of the ego, none
    overlapping another or the ego (8 m apart in a lane), cars and vans, 5-11 m/s."""
    rng = np.random.default_rng(seed)
    placed: list[Traffic] = []
    for _ in range(200 * max(count, 1)):
        if len(placed) == count:
            break
        candidate = Traffic(str(rng.choice(list(TYPES))), int(rng.integers(0, lanes)) - ego_lane,
                            round(float(rng.uniform(-25.0, 40.0)), 1), round(float(rng.uniform(5.0, 11.0)), 1))
        taken = [(0, 0.0)] + [(t.lane, t.gap) for t in placed]
        if all(lane != candidate.lane or abs(gap - candidate.gap) >= 8.0 for lane, gap in taken):
            placed.append(candidate)
    if len(placed) < count:
        raise AuthoringError(f"--random-traffic {count}: only {len(placed)} vehicles fit within 40 m of the ego "
                             f"on {lanes} lanes")
    return placed


def check_route(route: list) -> None:
    """Refuse a route that turns back on itself or crosses from an edge to one no car lane
    of it leads to (the loop's route frame needs both)."""
    for a, b in zip(route, route[1:]):
        if a.getFromNode() == b.getToNode() and a.getToNode() == b.getFromNode():
            raise AuthoringError(f"the ego's route turns back from {a.getID()} onto {b.getID()} (a U-turn); "
                                 "route it through a loop of streets instead")
        if not any(c.getToLane().allows("passenger") for lane in a.getLanes() if lane.allows("passenger")
                   for c in lane.getOutgoing() if c.getToLane().getEdge() == b):
            raise AuthoringError(f"no car lane of edge {a.getID()} leads to {b.getID()}: the ego's route cannot go "
                                 "from one to the other; give edges SUMO connects")


def ego_route(net, start: str | None, goal: str | None, length: float | None) -> list:
    """The edges of the ego's route (sumolib edges), checked (``check_route``)."""
    route = _ego_route(net, start, goal, length)
    check_route(route)
    return route


def _ego_route(net, start: str | None, goal: str | None, length: float | None) -> list:
    edges = {e.getID(): e for e in net.getEdges() if e.allows("passenger")}
    for flag, edge in (("--from", start), ("--to", goal)):
        if edge is not None and edge not in edges:
            near = ", ".join(sorted(edges)[:5])
            raise AuthoringError(f"{flag} {edge}: no edge cars may use has this id (some that do: {near})")
    if goal is not None:
        if start is None:
            raise AuthoringError("--to needs --from")
        path, _ = net.getShortestPath(edges[start], edges[goal], vClass="passenger")
        if not path:
            raise AuthoringError(f"--from {start} --to {goal}: no route for cars between them")
        return list(path)
    if length is None:
        raise AuthoringError("give --to EDGE or --length M")
    first = edges[start] if start else max(edges.values(), key=lambda e: (e.getLength(), e.getID()))
    route, total = [first], first.getLength()
    while total < length + GOAL_MARGIN + 30.0:  # the start position and the margin beyond the goal
        ahead = [e for e in route[-1].getOutgoing() if e.allows("passenger") and e not in route]
        if not ahead:
            break
        route.append(min(ahead, key=lambda e: (_turn(route[-1], e), e.getID())))
        total += route[-1].getLength()
    return route


def _turn(a, b) -> float:
    """|heading change| [rad] from the end of edge a to the start of edge b."""
    sa, sb = a.getShape(), b.getShape()
    ha = math.atan2(sa[-1][1] - sa[-2][1], sa[-1][0] - sa[-2][0])
    hb = math.atan2(sb[1][1] - sb[0][1], sb[1][0] - sb[0][0])
    return abs(math.remainder(hb - ha, 2 * math.pi))


def car_lanes(edge) -> list[int]:
    return [lane.getIndex() for lane in edge.getLanes() if lane.allows("passenger")]


def start_lane(edge, lane: int | None = None) -> int:
    """The ego's start lane: ``lane``, or the middle car lane (the right one of two)."""
    lanes = car_lanes(edge)
    if not lanes:
        raise AuthoringError(f"edge {edge.getID()}: no lane for cars")
    chosen = lanes[(len(lanes) - 1) // 2] if lane is None else lane
    if chosen not in lanes:
        raise AuthoringError(f"--lane {chosen}: edge {edge.getID()} has car lanes {lanes}")
    return chosen


def write_scenario(out: Path, net_file: Path, poly_files: list[Path], route: list, length: float | None,
                   traffic: list[Traffic], speed: float, lane: int | None = None, depart: float | None = None,
                   comment: str = "", others: list[Placed] = ()) -> Path:
    """``out`` (.sumocfg) and its routes beside it (``<stem>.rou.xml``); returns the routes' path.
    ``depart``: the ego's front along its first edge [m] (default: room for everything behind it);
    ``comment``: a line for the routes file's header; ``others``: vehicles on routes of their own."""
    first = route[0]
    lanes, ego_lane = car_lanes(first), start_lane(first, lane)
    behind = max([LENGTHS[t.type] - t.gap for t in traffic] + [0.0])
    depart = max(DEPART, 5.0 + behind) if depart is None else depart  # the ego's front
    total = sum(e.getLength() for e in route)
    if length is not None and depart + length + GOAL_MARGIN > total:
        raise AuthoringError(f"--length {length:g}: the route has {total - depart - GOAL_MARGIN:.0f} m to drive "
                             f"(it needs {GOAL_MARGIN:g} m beyond the goal); give a shorter --length or another --from")
    body = [EGO_TYPE]
    for kind, top, urge in sorted({(t.type, t.speed, t.keep_right or 0.0) for t in traffic} |
                                  {(p.type, p.speed, 0.0) for p in others}):
        changes = f' lcKeepRight="{urge:g}" lcSpeedGain="{urge:g}"' if urge else ""
        body.append(f'<vType id="{_type_id(kind, top, urge)}" {TYPES[kind]} maxSpeed="{top:g}" speedDev="0" '
                    f'sigma="0.2"{changes}/>')
    body.append(f'<route id="ego_route" edges="{" ".join(e.getID() for e in route)}"/>')
    params = '<param key="ladfn.ego" value="true"/>'
    if length is not None:
        params += f'<param key="ladfn.run_length" value="{length:g}"/>'
    params += f'<param key="ladfn.speed" value="{speed:g}"/>'
    body.append(f'<vehicle id="ego" type="ego_car" route="ego_route" depart="0" departPos="{depart:g}" '
                f'departLane="{ego_lane}" departSpeed="0">{params}</vehicle>')
    for k, t in enumerate(traffic):
        where = ego_lane + t.lane
        if where not in lanes:
            raise AuthoringError(f"traffic {k + 1} ({t.type}, lane {t.lane:+d}): edge {first.getID()} has car lanes "
                                 f"{lanes} and the ego starts in lane {ego_lane}")
        pos = depart + t.gap
        if not LENGTHS[t.type] <= pos <= first.getLength():
            raise AuthoringError(f"traffic {k + 1} ({t.type}, gap {t.gap:+g} m): its front would start at {pos:.0f} m "
                                 f"of edge {first.getID()}, which is {first.getLength():.0f} m long")
        kind = _type_id(t.type, t.speed, t.keep_right or 0.0)
        body.append(f'<vehicle id="{t.type}{k}" type="{kind}" route="ego_route" depart="0" '
                    f'departPos="{pos:g}" departLane="{where}" departSpeed="0"/>')
    for k, p in enumerate(sorted(others, key=lambda p: p.depart)):  # SUMO wants departures in order
        body.append(f'<vehicle id="{p.type}_r{k}" type="{_type_id(p.type, p.speed, 0.0)}" depart="{p.depart:g}" '
                    f'departPos="{p.position:g}" departLane="{p.lane}" departSpeed="0">'
                    f'<route edges="{" ".join(p.route)}"/></vehicle>')
    out = Path(out)
    routes = out.with_name(out.name.removesuffix(".sumocfg") + ".rou.xml")
    out.parent.mkdir(parents=True, exist_ok=True)

    def rel(*paths) -> str:  # paths in a .sumocfg are relative to it
        return saxutils.quoteattr(",".join(os.path.relpath(Path(p).resolve(), out.parent.resolve()) for p in paths))

    note = f": {saxutils.escape(comment).replace('--', '-')}" if comment else ""
    routes.write_text('<?xml version="1.0" encoding="UTF-8"?>\n'
                      f"<!-- written by tools/make_scenario.py{note} -->\n<routes>\n"
                      + "".join(f"    {line}\n" for line in body) + "</routes>\n")
    additional = f"        <additional-files value={rel(*poly_files)}/>\n" if poly_files else ""
    out.write_text('<?xml version="1.0" encoding="UTF-8"?>\n<configuration>\n    <input>\n'
                   f"        <net-file value={rel(net_file)}/>\n"
                   f"        <route-files value={rel(routes)}/>\n{additional}"
                   "    </input>\n    <time>\n        <step-length value=\"0.1\"/>\n    </time>\n</configuration>\n")
    return routes


def _type_id(kind: str, top: float, urge: float) -> str:
    return f"{kind}_{top:g}" + (f"_lc{urge:g}" if urge else "")


def read_net(path: Path):
    try:
        return sumolib.net.readNet(str(path))
    except Exception as err:  # sumolib raises whatever its parser met
        raise AuthoringError(f"{path}: not a readable SUMO network ({type(err).__name__}); "
                             "build one with netconvert or tools/import_osm.py") from None
