#!/usr/bin/env python
"""An OpenStreetMap extract to a SUMO network and a polygon file for the world.

    python tools/import_osm.py tools/osm/sample.osm --out networks/mine/
    python tools/make_scenario.py networks/mine/mine.net.xml --poly networks/mine/mine.poly.xml --length 150 \\
        --out scenarios/mine.sumocfg
    python -m ladfn_sumo.run scenarios/mine.sumocfg

netconvert keeps the roads cars may use (OSM's lanes, junctions joined, isolated edges
removed); polyconvert, with the typemap tools/osm/typemap.xml and --all-attributes, turns
buildings (keeping their height and building:levels tags), forests, woods, parks and
scrub, tree and street-lamp nodes into the polygons and POIs the world builder knows.
The polygons are then checked against the drivable road, one line for each that overlaps
it (the world clips them by default: world.overlaps). Writes OUT/<name>.net.xml and
OUT/<name>.poly.xml, <name> the folder's name.
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

from ladfn_sumo.errors import LadfnError, fail

TYPEMAP = ROOT / "tools" / "osm" / "typemap.xml"
NETCONVERT = ["--keep-edges.by-vclass", "passenger", "--remove-edges.isolated", "true", "--junctions.join", "true",
              "--geometry.remove", "true", "--roundabouts.guess", "true", "--tls.guess-signals", "true",
              "--no-turnarounds", "true", "--output.street-names", "true", "--no-warnings", "true"]
POLYCONVERT = ["--all-attributes", "true", "--osm.merge-relations", "0", "--no-warnings", "true"]


def tool(name: str) -> str:
    found = shutil.which(name, path=str(Path(sys.executable).parent)) or shutil.which(name)
    if found is None:
        fail(f"{name} not found: install the eclipse-sumo wheel (make setup)")
    return found


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("osm", type=Path, help="an OpenStreetMap .osm (XML) file")
    parser.add_argument("--out", type=Path, required=True, help="the network's folder, e.g. networks/mine/")
    parser.add_argument("--overwrite", action="store_true", help="replace the folder's network and polygons")
    args = parser.parse_args(argv)
    try:
        print(convert(args.osm, args.out, args.overwrite))
    except LadfnError as err:
        fail(str(err))


def convert(osm: Path, out: Path, overwrite: bool) -> str:
    from ladfn_sumo.errors import ScenarioError
    from ladfn_sumo.simulation.network import load_network
    from ladfn_sumo.world.static import WorldConfig, check_overlaps, read_shapes

    if not osm.is_file():
        raise ScenarioError(osm, "not found; give an OpenStreetMap .osm file")
    _check_extract(osm)
    name = out.resolve().name
    net, poly = out / f"{name}.net.xml", out / f"{name}.poly.xml"
    if not overwrite and (net.exists() or poly.exists()):
        raise ScenarioError(out, f"already holds {net.name} or {poly.name}; pass --overwrite to replace them")
    out.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=out, prefix=".import.") as scratch:  # both files appear, or neither
        tmp_net, tmp_poly = Path(scratch) / net.name, Path(scratch) / poly.name
        _run([tool("netconvert"), "--osm-files", str(osm), "-o", str(tmp_net), *NETCONVERT], osm, "netconvert")
        _run([tool("polyconvert"), "--net-file", str(tmp_net), "--osm-files", str(osm), "--type-file", str(TYPEMAP),
              "-o", str(tmp_poly), *POLYCONVERT], osm, "polyconvert")
        load_network(tmp_net)  # readable, with roads for cars
        tmp_net.replace(net)
        tmp_poly.replace(poly)
    network, shapes = load_network(net), read_shapes(poly)
    overlaps = check_overlaps(network, (poly,), WorldConfig())  # each reported as the world will treat it
    kinds = {}
    for shape in shapes:
        kinds[shape.type] = kinds.get(shape.type, 0) + 1
    edges = {lane.edge_id for lane in network.lanes if lane.drivable}
    summary = ", ".join(f"{n} {kind}" for kind, n in sorted(kinds.items()))
    return (f"{net}: {len(edges)} edges for cars\n{poly}: {summary or 'no shapes'}\n"
            f"{len(overlaps)} shapes overlap the drivable road (each reported above; the world clips them, "
            "world.overlaps)")


CAR_ROADS = {"motorway", "trunk", "primary", "secondary", "tertiary", "unclassified", "residential", "service",
             "living_street", "road", "motorway_link", "trunk_link", "primary_link", "secondary_link", "tertiary_link"}


def _check_extract(osm: Path) -> None:
    """Before netconvert: the file is XML, and has ways cars may use (netconvert would say
    only that it quit)."""
    import xml.etree.ElementTree as ET

    from ladfn_sumo.errors import ScenarioError

    try:
        root = ET.parse(osm).getroot()
    except ET.ParseError as err:
        line, column = err.position
        raise ScenarioError(osm, f"not valid XML at line {line}, column {column} ({str(err).split(':')[0]}); "
                            "export the extract again") from None
    roads = [way for way in root.iter("way") for tag in way.iter("tag")
             if tag.get("k") == "highway" and tag.get("v") in CAR_ROADS]
    if not roads:
        raise ScenarioError(osm, "holds no roads cars may use (no way tagged highway=primary, residential, ...); "
                            "export an extract with streets")


def _run(command: list[str], source: Path, what: str) -> None:
    done = subprocess.run(command, capture_output=True, text=True)
    if done.returncode != 0:
        from ladfn_sumo.errors import ScenarioError

        lines = [line.strip() for line in done.stderr.splitlines() if line.strip()]
        first = next((line for line in lines if line.startswith("Error")), lines[-1] if lines else "no message")
        raise ScenarioError(source, f"{what} failed: {first}")


if __name__ == "__main__":
    main()
