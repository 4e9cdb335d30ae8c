"""Any road in three commands: the shipped OpenStreetMap sample and a netgenerate grid,
each through tools/import_osm.py (the sample), tools/make_scenario.py and the run's CLI."""

from __future__ import annotations

import json
import subprocess
import sys
import xml.etree.ElementTree as ET

import pytest
from conftest import ROOT, sumo_tool

from ladfn_sumo.scenes import authoring


def _tool(name, *args, cwd):
    return subprocess.run([sys.executable, str(ROOT / "tools" / name), *map(str, args)], capture_output=True, text=True,
                          cwd=cwd)


def _run(scenario, out, cwd):
    done = subprocess.run([sys.executable, "-m", "ladfn_sumo.run", str(scenario), "--quiet", "--out", str(out)],
                          capture_output=True, text=True, cwd=cwd)
    assert done.returncode == 0, done.stderr[-2000:]
    return json.loads((out / "metrics.json").read_text())


def test_the_osm_sample_becomes_a_network_a_world_and_a_finished_run(tmp_path):
    imported = _tool("import_osm.py", ROOT / "tools" / "osm" / "sample.osm", "--out", tmp_path / "networks" / "mine",
                     cwd=tmp_path)
    assert imported.returncode == 0, imported.stderr
    net, poly = tmp_path / "networks" / "mine" / "mine.net.xml", tmp_path / "networks" / "mine" / "mine.poly.xml"
    shapes = ET.parse(poly).getroot()
    buildings = [p for p in shapes.iter("poly") if p.get("type") == "building"]
    params = [{q.get("key"): q.get("value") for q in b.iter("param")} for b in buildings]
    assert len(buildings) == 6 and sum("height" in p for p in params) == 2
    assert sum("building:levels" in p for p in params) == 2
    assert {p.get("type") for p in shapes.iter("poly")} == {"building", "forest", "park"}
    assert sum(p.get("type") == "natural.tree" for p in shapes.iter("poi")) == 6
    assert sum(p.get("type") == "highway.street_lamp" for p in shapes.iter("poi")) == 16
    assert "0 shapes overlap the drivable road" in imported.stdout
    again = _tool("import_osm.py", ROOT / "tools" / "osm" / "sample.osm", "--out", tmp_path / "networks" / "mine",
                  cwd=tmp_path)
    assert again.returncode == 2 and "--overwrite" in again.stderr and again.stderr.strip().count("\n") == 0

    made = _tool("make_scenario.py", net, "--poly", poly, "--from", "1000#0", "--length", 40, "--traffic",
                 "van:left:+6:8", "--out", tmp_path / "scenarios" / "mine.sumocfg", cwd=tmp_path)
    assert made.returncode == 0, made.stderr
    m = _run(tmp_path / "scenarios" / "mine.sumocfg", tmp_path / "out", tmp_path)
    assert m["end_reason"] == "goal" and m["world_overlaps"] == 0 and 38.0 < m["distance_m"] < 50.0
    assert m["avg_drift_m"] < 1.0


def test_a_netgenerate_grid_with_random_traffic_runs_to_the_goal(tmp_path):
    subprocess.run([sumo_tool("netgenerate"), "--grid", "--grid.number", "3", "--grid.length", "150",
                    "--default.lanenumber", "2", "--no-turnarounds", "true", "-o", str(tmp_path / "grid.net.xml")],
                   check=True, capture_output=True)
    made = _tool("make_scenario.py", "grid.net.xml", "--length", 40, "--random-traffic", 2, "--seed", 3,
                 "--out", "grid.sumocfg", cwd=tmp_path)
    assert made.returncode == 0, made.stderr
    vehicles = ET.parse(tmp_path / "grid.rou.xml").getroot().findall("vehicle")
    assert len(vehicles) == 3 and all(v.get("departSpeed") == "0" for v in vehicles)
    again = _tool("make_scenario.py", "grid.net.xml", "--length", 40, "--random-traffic", 2, "--seed", 3,
                  "--out", "grid2.sumocfg", cwd=tmp_path)
    assert (tmp_path / "grid2.rou.xml").read_text() == (tmp_path / "grid.rou.xml").read_text()  # the seed fixes it
    assert again.returncode == 0
    m = _run(tmp_path / "grid.sumocfg", tmp_path / "out", tmp_path)  # the grid's procedural dressing
    assert m["end_reason"] == "goal" and 38.0 < m["distance_m"] < 50.0


@pytest.mark.parametrize("args, expected", [
    (["--length", "40", "--traffic", "bus:left:+6:8"], "type 'bus' is not one of car, van"),
    (["--length", "40", "--traffic", "van:up:+6:8"], "LANE is left, right, same"),
    (["--length", "40", "--traffic", "van:left:+6:8"], "has car lanes [0, 1]"),  # the ego is in the left lane
    (["--from", "nowhere", "--length", "40"], "--from nowhere: no edge cars may use"),
    (["--length", "5000"], "--length 5000: the route has"),
    ([], "give --to EDGE or --length M"),
])
def test_make_scenario_refuses_what_it_cannot_build_in_one_line(tmp_path, args, expected):
    subprocess.run([sumo_tool("netgenerate"), "--grid", "--grid.number", "2", "--grid.length", "100",
                    "--default.lanenumber", "2", "-o", str(tmp_path / "g.net.xml")], check=True, capture_output=True)
    extra = ["--lane", "1"] if "van:left:+6:8" in args else []
    done = _tool("make_scenario.py", "g.net.xml", *args, *extra, "--out", "s.sumocfg", cwd=tmp_path)
    assert done.returncode == 2 and expected in done.stderr, done.stderr
    assert done.stderr.strip().count("\n") == 0 and not (tmp_path / "s.sumocfg").exists()


def test_traffic_specs_parse_as_documented():
    assert authoring.Traffic.parse("van:left:+6:8") == authoring.Traffic("van", 1, 6.0, 8.0)
    assert authoring.Traffic.parse("car:right:-10:7.5") == authoring.Traffic("car", -1, -10.0, 7.5)
    assert authoring.Traffic.parse("car:-2:15:9") == authoring.Traffic("car", -2, 15.0, 9.0)
