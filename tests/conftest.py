"""Shared fixtures: the shipped scenes and tiny scenes made with SUMO's own tools."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
# the v1 scene: a detailed world (lamps, parking) and a car and a van
SCENE3 = ROOT / "scenarios" / "v1" / "scene3.sumocfg"


def sumo_tool(name: str) -> str:
    return shutil.which(name, path=str(Path(sys.executable).parent)) or name


def write_sumocfg(folder: Path, net: str, routes: str, additional: str | None = None, name: str = "tiny") -> Path:
    extra = f'<additional-files value="{additional}"/>' if additional else ""
    cfg = folder / f"{name}.sumocfg"
    cfg.write_text(
        f'<configuration><input><net-file value="{net}"/><route-files value="{routes}"/>{extra}'
        "</input></configuration>\n"
    )
    return cfg


def straight_network(folder: Path, length: float = 150.0, lanes: int = 3) -> Path:
    """A straight one-way road built with netconvert."""
    (folder / "n.nod.xml").write_text(
        f'<nodes><node id="w" x="0" y="0"/><node id="e" x="{length}" y="0"/></nodes>\n')
    (folder / "n.edg.xml").write_text(
        f'<edges><edge id="main" from="w" to="e" numLanes="{lanes}" width="3.5" spreadType="center" speed="14"/>'
        '</edges>\n')
    net = folder / "n.net.xml"
    subprocess.run([sumo_tool("netconvert"), "-n", str(folder / "n.nod.xml"), "-e", str(folder / "n.edg.xml"),
                    "-o", str(net), "--offset.disable-normalization", "true", "--no-warnings", "true"],
                   check=True, capture_output=True)
    return net


def routes(folder: Path, vehicles: str, ego: bool = True, edges: str = "main", run_length: float = 60.0) -> Path:
    ego_xml = (
        '<vehicle id="ego" type="car" route="r" depart="0" departPos="20" departLane="1" departSpeed="8">'
        f'<param key="ladfn.ego" value="true"/><param key="ladfn.run_length" value="{run_length}"/></vehicle>'
        if ego else ""
    )
    path = folder / "r.rou.xml"
    path.write_text(
        '<routes><vType id="car" length="4.5" width="1.8" height="1.5" maxSpeed="8" sigma="0"/>'
        '<vType id="van" vClass="delivery" length="5.8" width="2.1" height="2.6" maxSpeed="8" sigma="0"/>'
        f'<route id="r" edges="{edges}"/>{ego_xml}{vehicles}</routes>\n'
    )
    return path


@pytest.fixture
def tiny_scene(tmp_path: Path) -> Path:
    """A 150 m three-lane road, no polygons (procedural dressing), a van beside the ego."""
    straight_network(tmp_path)
    routes(tmp_path,
           '<vehicle id="van" type="van" route="r" depart="0" departPos="24" departLane="2" departSpeed="8"/>')
    return write_sumocfg(tmp_path, "n.net.xml", "r.rou.xml")
