"""A scenario is a standard SUMO ``.sumocfg``; what SUMO has no field for lives in
``<param key="ladfn.*">`` entries on the ego's ``<vehicle>`` so the files stay valid SUMO.

Recognised ego parameters:

=====================  ==========================================================
``ladfn.ego``          ``true`` marks the one vehicle whose motion we control
``ladfn.run_length``   distance to drive along the route before the goal [m]
                       (default: the route's length from the start less
                       ``run.goal_margin``, 40 m)
``ladfn.speed``        cruise speed when no traffic is near [m/s] (default 8)
=====================  ==========================================================

Everything is checked before SUMO starts, so a bad file stops with one sentence that
names it and says what to fix.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

from ladfn_sumo.errors import ScenarioError

EGO_KEY = "ladfn.ego"
RUN_LENGTH_KEY = "ladfn.run_length"
SPEED_KEY = "ladfn.speed"
DEFAULT_SPEED = 8.0  # [m/s]


@dataclass(frozen=True)
class Scenario:
    """The files of a scenario and the ego facts read from them."""

    config_path: Path
    net_file: Path
    route_files: tuple[Path, ...]
    additional_files: tuple[Path, ...]
    ego_id: str
    ego_route: tuple[str, ...]  # edge ids, empty when SUMO routes a trip itself
    run_length: float | None  # [m]; None: the route's length minus a margin
    cruise_speed: float  # [m/s]

    @property
    def name(self) -> str:
        return self.config_path.stem


def parse_xml(path: Path, what: str) -> ET.Element:
    """The root of an XML file, or a ScenarioError naming the file and the fix."""
    if not path.is_file():
        raise ScenarioError(path, f"{what} not found; check the path")
    try:
        return ET.parse(path).getroot()
    except ET.ParseError as err:
        raise ScenarioError(path, f"is not well-formed XML ({err}); fix the file") from None


def load_scenario(config_path: str | Path) -> Scenario:
    """Read and check a ``.sumocfg`` and the files it names."""
    path = Path(config_path)
    if path.suffix != ".sumocfg":
        raise ScenarioError(path, "is not a SUMO configuration; pass a .sumocfg file")
    root = parse_xml(path, "scenario file")
    if root.tag not in ("configuration", "sumoConfiguration"):
        raise ScenarioError(path, f"has root <{root.tag}>, expected <configuration>")
    net = _input_files(root, path, "net-file")
    if len(net) != 1:
        raise ScenarioError(path, 'must name exactly one <net-file value="..."/> in <input>')
    routes = _input_files(root, path, "route-files")
    if not routes:
        raise ScenarioError(path, 'names no <route-files>; add the routes holding the ego')
    additional = _input_files(root, path, "additional-files")
    for file in (*net, *routes, *additional):
        if not file.is_file():
            raise ScenarioError(path, f"names {file}, which does not exist")
    edges = _network_edges(net[0])
    for file in additional:
        parse_xml(file, "additional file")
    ego, ego_file = _find_ego(routes, path)
    ego_route = _ego_route(ego, routes)
    unknown = [edge for edge in ego_route if edge not in edges]
    if unknown:
        raise ScenarioError(ego_file, f"the ego's route uses edge {unknown[0]!r}, which {net[0].name} lacks")
    return Scenario(
        config_path=path,
        net_file=net[0],
        route_files=routes,
        additional_files=additional,
        ego_id=ego.get("id", ""),
        ego_route=ego_route,
        run_length=_positive_param(ego, RUN_LENGTH_KEY, ego_file, None),
        cruise_speed=_positive_param(ego, SPEED_KEY, ego_file, DEFAULT_SPEED),
    )


def _network_edges(path: Path) -> set[str]:
    """The ids of the network's normal edges; SUMO itself crashes on a net without them."""
    root = parse_xml(path, "network file")
    edges = {e.get("id", "") for e in root.iter("edge") if e.get("function") != "internal"}
    if root.tag != "net" or root.find("location") is None or not edges:
        raise ScenarioError(path, "is not a SUMO network with edges; rebuild it with netconvert")
    return edges


def _input_files(root: ET.Element, path: Path, option: str) -> tuple[Path, ...]:
    values = [el.get("value", "") for el in root.iter(option)]
    names = [name.strip() for value in values for name in value.split(",") if name.strip()]
    return tuple((path.parent / name).resolve() for name in names)


def _find_ego(routes: tuple[Path, ...], config: Path) -> tuple[ET.Element, Path]:
    found = []
    for file in routes:
        for vehicle in parse_xml(file, "route file").iter():
            if vehicle.tag in ("vehicle", "trip") and _param(vehicle, EGO_KEY) == "true":
                found.append((vehicle, file))
    names = ", ".join(str(f) for f in routes)
    if not found:
        raise ScenarioError(
            config,
            f"no vehicle in its routes ({names}) is the ego; add "
            f'<param key="{EGO_KEY}" value="true"/> inside the ego\'s <vehicle>',
        )
    if len(found) > 1:
        ids = ", ".join(v.get("id", "?") for v, _ in found)
        raise ScenarioError(config, f"has {len(found)} egos ({ids}); mark exactly one")
    vehicle, file = found[0]
    if not vehicle.get("id"):
        raise ScenarioError(file, "the ego <vehicle> has no id; give it one")
    return vehicle, file


def _ego_route(ego: ET.Element, routes: tuple[Path, ...]) -> tuple[str, ...]:
    inline = ego.find("route")
    if inline is not None:
        return tuple(inline.get("edges", "").split())
    route_id = ego.get("route")
    if route_id is None:
        return ()  # a trip: SUMO computes the route, read it from SUMO once inserted
    for file in routes:
        for route in parse_xml(file, "route file").iter("route"):
            if route.get("id") == route_id:
                return tuple(route.get("edges", "").split())
    return ()


def _param(element: ET.Element, key: str) -> str | None:
    for param in element.findall("param"):
        if param.get("key") == key:
            return param.get("value", "").strip().lower()
    return None


def _positive_param(
    element: ET.Element, key: str, file: Path, default: float | None
) -> float | None:
    raw = _param(element, key)
    if raw is None:
        return default
    try:
        value = float(raw)
    except ValueError:
        value = -1.0
    if not value > 0:
        raise ScenarioError(file, f'{key}="{raw}" must be a positive number')
    return value
