"""Bad numbers on the command line stop the CLI and every tool before anything runs: one
line naming the flag, exit status 2, nothing written."""

from __future__ import annotations

import subprocess
import sys

import pytest
from conftest import ROOT

SCENE = str(ROOT / "scenarios" / "scene3.sumocfg")
TOOLS = ROOT / "tools"


@pytest.mark.parametrize("command, expected", [
    (["-m", "ladfn_sumo.run", SCENE, "--seed", "-1"], "--seed -1: give 0 or more"),
    (["-m", "ladfn_sumo.run", SCENE, "--lidar-range", "0"], "--lidar-range 0: give more than 0"),
    ([TOOLS / "reproduce_paper.py", "--ranges", "-3"], "--ranges -3: give more than 0"),
    ([TOOLS / "reproduce_paper.py", "--ranges", "500"], "--ranges 500, --odometry loam: lidar.range"),
    ([TOOLS / "reproduce_paper.py", "--seeds", "0"], "--seeds 0: give 1 or more"),
    ([TOOLS / "calibrate_odometry.py", "--seeds", "0"], "--seeds 0: give 1 or more"),
    ([TOOLS / "calibrate_odometry.py", "--lidar", "channels=0"], "--lidar 'channels=0': channels:"),
    ([TOOLS / "calibrate_odometry.py", "--lidar", "beams=64"], "--lidar 'beams=64': beams: Extra inputs"),
    ([TOOLS / "calibrate_odometry.py", "--variant", "v:kiss.voxel=x"], "--variant 'v:kiss.voxel=x': kiss.voxel"),
    ([TOOLS / "eval_planner.py", "--closed-loop", "--count", "0"], "--count 0: give 1 or more"),
    ([TOOLS / "train_planner.py", "--envs", "0"], "--envs 0: give 1 or more"),
    ([TOOLS / "junction_benchmark.py", "--routes", "0"], "--routes 0: give 1 or more"),
    ([TOOLS / "regime_map.py", "--config", "missing.yaml"], "missing.yaml: config file not found"),
    ([TOOLS / "reproduce_paper.py", "--config", "missing.yaml"], "missing.yaml: config file not found"),
    ([TOOLS / "preview_world.py", SCENE, "--lidar-range", "-5"], "--lidar-range -5: give more than 0"),
    ([TOOLS / "make_scenario.py", "x.net.xml", "--speed", "0", "--out", "x.sumocfg"], "--speed 0: give more than 0"),
    ([TOOLS / "bench_loop.py", "--seed", "-2"], "--seed -2: give 0 or more"),
])
def test_a_bad_number_is_one_line_and_exit_2_with_nothing_written(tmp_path, command, expected):
    out = tmp_path / "out"
    no_out = ("make_scenario.py", "bench_loop.py", "calibrate_odometry.py", "train_planner.py")
    extra = [] if any(str(c).endswith(no_out) for c in command) else ["--out", str(out)]
    done = subprocess.run([sys.executable, *map(str, command), *extra], capture_output=True, text=True, cwd=tmp_path)
    assert done.returncode == 2, done.stderr[-1000:]
    assert done.stderr.strip().count("\n") == 0 and expected in done.stderr, done.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == [], "something was written"


@pytest.mark.parametrize("text, expected", [
    ('<osm version="0.6"><node id="1"', "not valid XML at line 1"),
    ('<osm version="0.6"><node id="1" lat="48" lon="11"/></osm>', "holds no roads cars may use"),
])
def test_import_osm_says_what_is_wrong_with_the_extract(tmp_path, text, expected):
    (tmp_path / "x.osm").write_text(text)
    done = subprocess.run([sys.executable, str(TOOLS / "import_osm.py"), "x.osm", "--out", "net"], capture_output=True,
                          text=True, cwd=tmp_path)
    assert done.returncode == 2 and done.stderr.strip().count("\n") == 0 and expected in done.stderr, done.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["x.osm"]
