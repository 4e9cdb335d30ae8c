"""tools/lane_changes.py finds the traffic's lane changes in SUMO's own trajectory output
and says how long each vehicle moved sideways: in one step with SUMO's default lane
change, over the given duration with its continuous one."""

from __future__ import annotations

import re
import subprocess
import sys
import xml.etree.ElementTree as ET

import pytest
from conftest import ROOT, routes, straight_network, write_sumocfg

VAN = ('<vehicle id="van" type="van" route="r" depart="0" departPos="45" departLane="2" departSpeed="8" '
       'arrivalLane="0"/>')  # SUMO takes it across the ego's lane to the rightmost to arrive there


@pytest.fixture(scope="module", params=[0, 2], ids=["instant", "over 2 s"])
def run(request, tmp_path_factory):
    """A 90 m Vanilla Stanley run with SUMO's FCD of it, lane changes instant or over 2 s
    (``sumo.lane_change_duration``)."""
    folder = tmp_path_factory.mktemp("lane_changes")
    straight_network(folder, length=200.0)
    routes(folder, VAN, run_length=90.0)
    scene = write_sumocfg(folder, "n.net.xml", "r.rou.xml")
    fcd, duration = folder / "fcd.xml", request.param
    extra = ["--fcd-output", str(fcd), "--fcd-output.attributes", "lane,pos,posLat"]
    (folder / "fcd.yaml").write_text(f"sumo: {{lane_change_duration: {duration}, extra_args: {extra}}}\n")
    done = subprocess.run([sys.executable, "-m", "ladfn_sumo.run", str(scene), "--method", "stanley", "--config",
                           str(folder / "fcd.yaml"), "--out", str(folder / "run"), "--quiet"],
                          capture_output=True, text=True, cwd=ROOT)
    assert done.returncode == 0, done.stderr
    return folder / "run", fcd, duration


def _tool(*args):
    return subprocess.run([sys.executable, str(ROOT / "tools" / "lane_changes.py"), *map(str, args)],
                          capture_output=True, text=True)


def _lanes(fcd, vehicle):
    """The vehicle's lanes in the order it drove them, read from the XML directly."""
    seen = []
    for step in ET.parse(fcd).getroot():
        for v in step:
            if v.get("id") == vehicle and (not seen or seen[-1] != v.get("lane")):
                seen.append(v.get("lane"))
    return seen


def test_each_lane_change_is_found_with_how_long_the_van_moved_sideways(run):
    folder, fcd, duration = run
    done = _tool(folder, "--fcd", fcd)
    assert done.returncode == 0, done.stderr
    rows = [[c.strip() for c in line.split("|")[1:-1]] for line in done.stdout.splitlines()
            if line.startswith("| ") and not line.startswith("| t [s]")]
    lanes = _lanes(fcd, "van")
    assert lanes[:3] == ["main_2", "main_1", "main_0"]  # the scene does what it is for
    assert [r[2] for r in rows] == [f"{a} -> {b}" for a, b in zip(lanes, lanes[1:])]
    assert all(r[1] == "van" and float(r[4]) > 0 for r in rows)  # ahead of the ego
    sideways = [float(r[5]) for r in rows]
    if duration:
        assert all(duration - 0.35 <= s <= duration for s in sideways), sideways
    else:
        assert sideways == [0.0] * len(rows)
    assert all(r[6] != "-" and r[7] != "-" for r in rows)  # the estimate's error in each window, from the trace


def test_a_missing_cut_or_incomplete_fcd_is_one_line(run, tmp_path):
    folder, fcd, _ = run
    text = fcd.read_text()
    cases = {tmp_path / "missing.xml": None, tmp_path / "cut.xml": text[:len(text) // 2],  # SUMO did not finish
             tmp_path / "nolat.xml": re.sub(r' posLat="[^"]*"', "", text)}  # written without posLat
    for path, content in cases.items():
        if content is not None:
            path.write_text(content)
        done = _tool(folder, "--fcd", path)
        assert done.returncode == 2 and done.stderr.count("\n") == 1 and path.name in done.stderr, done.stderr
    assert "posLat" in done.stderr
