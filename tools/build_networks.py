#!/usr/bin/env python
"""Regenerate every ``networks/<name>/<name>.net.xml`` from its plain-XML sources with
SUMO's own ``netconvert``.

Each folder under ``networks/`` holds the hand-editable sources: ``<name>.nod.xml`` and
``<name>.edg.xml`` (netconvert's plain format) and ``<name>.poly.xml`` (a SUMO additional
file of building/vegetation polygons and tree/lamp POIs, read as is by the world
builder; ``polyconvert`` is the tool for bringing such shapes from OpenStreetMap).

    python tools/build_networks.py            # all networks
    python tools/build_networks.py scene3     # one
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
from pathlib import Path

from ladfn_sumo.errors import fail

ROOT = Path(__file__).resolve().parent.parent
NETWORKS = ROOT / "networks"

# Keep the sources' coordinates (polygons are drawn in them) and a plain road layout.
NETCONVERT_OPTIONS = [
    "--offset.disable-normalization", "true",
    "--no-turnarounds", "true",
    "--junctions.corner-detail", "5",
    "--output.street-names", "false",
    "--no-warnings", "true",
]


def netconvert() -> str:
    found = shutil.which("netconvert", path=str(Path(sys.executable).parent)) or shutil.which("netconvert")
    if found is None:
        fail("netconvert not found: install the eclipse-sumo wheel (make setup)")
    return found


def build(folder: Path) -> Path:
    name = folder.name
    nodes, edges = folder / f"{name}.nod.xml", folder / f"{name}.edg.xml"
    for source in (nodes, edges):
        if not source.is_file():
            fail(f"{source}: missing; a network folder needs {name}.nod.xml and {name}.edg.xml")
    out = folder / f"{name}.net.xml"
    cmd = [netconvert(), "-n", str(nodes), "-e", str(edges), "-o", str(out), *NETCONVERT_OPTIONS]
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        last = [line for line in done.stderr.splitlines() if line.strip()][-1:] or ["no message"]
        fail(f"netconvert failed on {folder}: {last[0].strip()}; fix the .nod.xml / .edg.xml")
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("names", nargs="*", help="network folders under networks/ (default: all)")
    args = parser.parse_args()
    folders = [NETWORKS / n for n in args.names] or sorted(  # imported networks (no .nod.xml) are left as they are
        p for p in NETWORKS.iterdir() if p.is_dir() and (p / f"{p.name}.nod.xml").is_file())
    for folder in folders:
        print(f"{build(folder).relative_to(ROOT)}")


if __name__ == "__main__":
    main()
