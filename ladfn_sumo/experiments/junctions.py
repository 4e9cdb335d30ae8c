"""The junction benchmark: seeded routes with turns through signalled junctions, on a
netgenerate grid and on the shipped OpenStreetMap sample, driven by every method, with the
traffic SUMO drives along the route and across it.

Route ``k`` of seed ``S`` comes from ``numpy.random.default_rng([S, k])`` alone: every third
one an OSM route (a turn at the sample's junctions), the others a walk of three edges on
the grid with at least one turn and no U-turn; two vehicles along the route and three
across its junctions (``scenes.authoring``'s ``spread_traffic`` and ``crossing_traffic``).
Each run is the sweep's (``sweep.run_job``); ``summarise`` counts goals, collisions,
departures and the signals (red lights met, stood at, run; standing inside a junction) and
the peak lateral acceleration in the turns.
"""

from __future__ import annotations

import json
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ladfn_sumo.experiments import sweep
from ladfn_sumo.scenes import authoring

GRID = ["--grid", "--grid.number", "4", "--grid.length", "100", "--default.lanenumber", "2", "--tls.guess", "true",
        "--no-turnarounds", "true"]  # 4 x 4 nodes 100 m apart, 2 lanes each way, lights where four roads meet
COLUMNS = ("route", "network", "turns", "label", "odometry", "end_reason", "collided_with", "distance_m", "avg_drift_m",
           "final_drift_m", "red_met", "red_stopped", "red_run", "junction_standstill_ticks", "turn_lateral_accel_max")


@dataclass(frozen=True)
class RouteSpec:
    name: str
    network: str  # "grid" or "osm"
    edges: tuple[str, ...]
    turns: str  # SUMO's directions at its junctions, e.g. "rl"
    seed: int


def networks(folder: Path, root: Path) -> dict[str, tuple[Path, list[Path]]]:
    """The grid (netgenerate) and the OSM sample (tools/import_osm.py) in ``folder``: name ->
    (net file, polygon files)."""
    from ladfn_sumo.scenes.road import netconvert

    grid = folder / "grid" / "grid.net.xml"
    if not grid.is_file():
        grid.parent.mkdir(parents=True, exist_ok=True)
        tool = str(Path(netconvert()).with_name("netgenerate"))
        subprocess.run([tool, *GRID, "-o", str(grid)], check=True, capture_output=True)
    sample = folder / "osm" / "osm.net.xml"
    if not sample.is_file():
        done = subprocess.run([sys.executable, str(root / "tools" / "import_osm.py"),
                               str(root / "tools" / "osm" / "sample.osm"), "--out", str(sample.parent)],
                              capture_output=True, text=True)
        if done.returncode != 0:
            raise RuntimeError(done.stderr.strip().splitlines()[-1])
    return {"grid": (grid, []), "osm": (sample, [sample.with_name("osm.poly.xml")])}


def draw(seed: int, index: int, nets: dict) -> RouteSpec:
    """Route ``index`` of ``seed``."""
    rng = np.random.default_rng([seed, index])
    kind = "osm" if index % 3 == 2 else "grid"
    net = authoring.read_net(nets[kind][0])
    walks = _walks(net, 2 if kind == "osm" else 3, 150.0)
    edges, turns = walks[int(rng.integers(len(walks)))]
    return RouteSpec(f"j{index:03d}", kind, edges, turns, index)


def _walks(net, count: int, least: float) -> list[tuple[tuple[str, ...], str]]:
    """Every walk of ``count`` car edges with a turn (l or r) among its junctions, no U-turn,
    at least ``least`` metres long; sorted, so a seed picks the same one every time."""
    out = []

    def extend(walk: list, turns: str) -> None:
        if len(walk) == count:
            if any(t in "lrLR" for t in turns) and sum(e.getLength() for e in walk) >= least:
                out.append((tuple(e.getID() for e in walk), turns))
            return
        for edge, links in sorted(walk[-1].getOutgoing().items(), key=lambda item: item[0].getID()):
            if not edge.allows("passenger") or edge in walk or edge.getToNode() == walk[-1].getFromNode():
                continue
            extend(walk + [edge], turns + links[0].getDirection())

    for edge in sorted(net.getEdges(), key=lambda e: e.getID()):
        if edge.allows("passenger") and not edge.isSpecial():
            extend([edge], "")
    return sorted(out)


def write(spec: RouteSpec, nets: dict, folder: Path) -> Path:
    """The route's scenario (routes, traffic along it and across it) in ``folder``; its .sumocfg."""
    net_file, polys = nets[spec.network]
    net = authoring.read_net(net_file)
    route = [net.getEdge(e) for e in spec.edges]
    authoring.check_route(route)
    others = authoring.spread_traffic(2, spec.seed, route, authoring.DEPART) + \
        authoring.crossing_traffic(3, spec.seed, route)
    cfg = folder / spec.name / f"{spec.name}.sumocfg"
    authoring.write_scenario(cfg, net_file, polys, route, None, [], 8.0, others=others,
                             comment=f"{spec.network} {' '.join(spec.edges)} (turns {spec.turns})")
    return cfg


def collect(jobs: list[sweep.Job], specs: dict[str, RouteSpec], out: Path) -> list[dict]:
    rows = []
    for job in jobs:
        path = out / job.folder / "metrics.json"
        if path.is_file():
            m = json.loads(path.read_text())
            spec = specs[job.scene]
            rows.append({**{k: m.get(k) for k in COLUMNS}, "route": job.scene, "network": spec.network,
                         "turns": spec.turns, "label": job.label, "odometry": job.odometry})
    return rows


def summary_markdown(rows: list[dict], limit: float) -> str:
    lines = ["| estimator | method | runs | goal | collisions | departures | timeouts | red lights met | stood at red "
             "| ran a red | ticks standing in a junction | turn lateral accel max m/s^2 | avg drift m (median) |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    keys = sorted({(r["odometry"], r["label"]) for r in rows}, key=lambda k: (k[0], list(sweep.METHODS).index(k[1])))
    for odometry, label in keys:
        group = [r for r in rows if (r["odometry"], r["label"]) == (odometry, label)]
        count = lambda reason: sum(r["end_reason"] == reason for r in group)  # noqa: E731
        collisions = sum(str(r["end_reason"]).startswith("collision") for r in group)
        lateral = max(float(r.get("turn_lateral_accel_max") or 0.0) for r in group)
        drift = np.median([float(r["avg_drift_m"]) for r in group])
        lines.append(f"| {odometry} | {label} | {len(group)} | {count('goal')} | {collisions} "
                     f"| {count('road departure')} | {count('timeout')} | {sum(r['red_met'] or 0 for r in group)} "
                     f"| {sum(r['red_stopped'] or 0 for r in group)} | {sum(r['red_run'] or 0 for r in group)} "
                     f"| {sum(r['junction_standstill_ticks'] or 0 for r in group)} | {lateral:.2f}"
                     f"{' (over ' + format(limit, 'g') + ')' if lateral > limit else ''} | {drift:.3f} |")
    return "\n".join(lines) + "\n"
