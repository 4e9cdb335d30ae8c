"""End-to-end closed-loop runs on tiny scenes: every file written, sane metrics,
determinism, collisions reported, bad input refused in one sentence."""

from __future__ import annotations

import csv
import json
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
from conftest import ROOT, routes, straight_network, write_sumocfg

from ladfn_sumo.experiments.outputs import read_tum
from ladfn_sumo.experiments.report import FILES
from ladfn_sumo.run import main as run_main


@pytest.fixture
def short_scene(tmp_path):
    """A 140 m road with buildings on the left (procedural dressing off), 40 m to drive,
    a car alongside."""
    straight_network(tmp_path, length=140.0)
    routes(tmp_path, '<vehicle id="car" type="car" route="r" depart="0" departPos="24" departLane="0" '
           'departSpeed="0"/>', run_length=40.0)
    (tmp_path / "p.poly.xml").write_text(
        '<additional>'
        + "".join(f'<poly id="b{k}" type="building" shape="{x},10 {x + 12},10 {x + 12},22 {x},22">'
                  f'<param key="height" value="{10 + 3 * k}"/></poly>' for k, x in enumerate(range(0, 130, 18)))
        + "</additional>")
    return write_sumocfg(tmp_path, "n.net.xml", "r.rou.xml", "p.poly.xml")


def _run(cfg, out, *flags):
    run_main([str(cfg), "--out", str(out), "--quiet", *flags])
    return json.loads((out / "metrics.json").read_text())


@pytest.mark.parametrize("method", ["stanley", "ladfn"])
def test_a_short_run_writes_every_file_with_sane_metrics(short_scene, tmp_path, method):
    out = tmp_path / f"out_{method}"
    m = _run(short_scene, out, "--method", method)
    assert sorted(p.name for p in out.iterdir()) == sorted(FILES)
    for key in ("avg_drift_m", "final_drift_m", "yaw_offset_deg", "ape_rmse_m", "distance_m", "collision", "odometry",
                "filter", "lidar_range_m", "seed", "method", "scene", "end_reason"):
        assert key in m
    assert m["end_reason"] == "goal" and not m["collision"]
    assert 38.0 < m["distance_m"] < 50.0
    assert 0.0 <= m["avg_drift_m"] < 1.0 and 0.0 <= m["final_drift_m"] < 1.5
    assert m["method"] == method and m["odometry"] == "loam" and m["lidar_range_m"] == 45.0  # a car has an IMU
    times, gt = read_tum(out / "gt.tum")
    _, est = read_tum(out / "est.tum")
    assert len(times) == len(est) == m["ticks"]
    np.testing.assert_allclose(gt[0], np.eye(4), atol=1e-9)
    np.testing.assert_allclose(est[0], np.eye(4), atol=1e-9)
    # trace.csv: a row a tick, agreeing with the trajectories and the metrics
    from ladfn_sumo.loop import TRACE

    with open(out / "trace.csv", newline="") as handle:
        rows = list(csv.DictReader(handle))
    assert list(rows[0]) == list(TRACE) and len(rows) == m["ticks"]
    error = np.array([float(r["xy_error_m"]) for r in rows])
    np.testing.assert_allclose(error, np.linalg.norm(est[:, :2, 3] - gt[:, :2, 3], axis=1), atol=2e-4)
    assert abs(float(rows[-1]["yaw_error_deg"])) == pytest.approx(m["yaw_offset_deg"], abs=1e-3)
    assert float(rows[-1]["s_m"]) == pytest.approx(40.0, abs=1.5)  # the goal, 40 m along
    speed = np.array([float(r["speed_ms"]) for r in rows])
    assert speed[0] < 0.5 and 5.0 < speed.max() <= 12.0  # from rest; the planner may go faster than 8 m/s
    share = np.array([float(r["vehicle_share"]) for r in rows])
    assert share.max() > 0.0 and share.max() < 0.5  # the car alongside is seen
    assert all(r["gap_m"] != "" for r in rows)  # the car is there throughout
    # timing.json: the stages' wall times, and the estimator's counted work (loam deskews every sweep at least once)
    timing = json.loads((out / "timing.json").read_text())
    assert timing["odometry"] > 0.0 and timing["lidar"] > 0.0
    work = timing["odometry_work"]
    assert work["deskew rounds"] >= m["ticks"] - 1 and work["pairings"] >= work["deskew rounds"]


def test_the_oracle_odometry_is_the_truth_and_the_rest_of_the_loop_runs_as_usual(short_scene, tmp_path):
    m = _run(short_scene, tmp_path / "oracle", "--method", "ladfn", "--odometry", "oracle")
    times, gt = read_tum(tmp_path / "oracle" / "gt.tum")
    _, est = read_tum(tmp_path / "oracle" / "est.tum")
    np.testing.assert_allclose(est, gt, atol=1e-6)  # TUM's printed precision
    assert m["odometry"] == "oracle" and m["avg_drift_m"] < 1e-6 and m["end_reason"] == "goal"
    assert "odometry_work" not in json.loads((tmp_path / "oracle" / "timing.json").read_text())  # it counts nothing
    # the car starts one 3.5 m lane to the right and the planner heads left, for the buildings:
    # box to box, never closer than a lane less the two half-widths (1.7 m), less a little for the start
    assert 1.4 < m["min_gap_m"] < 30.0
    # planner.start_hold (4 s by default): until then the ego drives as Vanilla Stanley does, tick for tick
    # (the same seed: the same trace); from rest without it, the first plan leaves the lane within 3 s
    stanley = _run(short_scene, tmp_path / "stanley", "--method", "stanley", "--odometry", "oracle")
    (tmp_path / "unheld.yaml").write_text("planner:\n  start_hold: 0\n")
    unheld = _run(short_scene, tmp_path / "unheld", "--method", "ladfn", "--odometry", "oracle",
                  "--config", str(tmp_path / "unheld.yaml"))
    assert stanley["end_reason"] == unheld["end_reason"] == "goal"
    rows = {}
    for name in ("oracle", "stanley", "unheld"):
        with open(tmp_path / name / "trace.csv", newline="") as handle:
            rows[name] = [r for r in csv.DictReader(handle) if float(r["t"]) < 3.95]
    assert len(rows["oracle"]) == 39 and rows["oracle"] == rows["stanley"]
    lateral = np.array([float(r["y_m"]) for r in rows["unheld"] if float(r["t"]) < 3.0])
    assert np.ptp(lateral) > 0.5 and rows["unheld"] != rows["stanley"]


def test_same_seed_twice_gives_identical_metrics(short_scene, tmp_path):
    first = _run(short_scene, tmp_path / "a", "--method", "stanley", "--filter", "--seed", "4")
    second = _run(short_scene, tmp_path / "b", "--method", "stanley", "--filter", "--seed", "4")
    assert first == second
    assert first["filter"] is True and first["seed"] == 4


def test_a_car_that_cannot_brake_ends_the_run_with_a_collision(tmp_path):
    """A fast car behind the ego in its lane whose brakes cannot stop it in time."""
    straight_network(tmp_path, length=160.0)
    routes(tmp_path, '<vType id="no_brakes" length="4.5" width="1.8" height="1.5" maxSpeed="15" decel="0.3" '
                     'emergencyDecel="0.3" sigma="0"/>'
                     '<vehicle id="rammer" type="no_brakes" route="r" depart="0" departPos="2" departLane="1" '
                     'departSpeed="15" insertionChecks="none"/>', run_length=60.0)
    m = _run(write_sumocfg(tmp_path, "n.net.xml", "r.rou.xml"), tmp_path / "out", "--method", "stanley")
    assert m["end_reason"] == "collision" and m["collision"] is True
    assert m["distance_m"] < 40.0


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "ladfn_sumo.run", *map(str, args)], capture_output=True, text=True,
                          cwd=ROOT)


def test_bad_input_stops_with_one_clear_line_and_keeps_earlier_results(short_scene, tmp_path):
    out = tmp_path / "kept"
    out.mkdir()
    (out / "metrics.json").write_text('{"earlier": true}')
    for args, expected in [
        ((tmp_path / "missing.sumocfg",), "missing.sumocfg: scenario file not found"),
        ((short_scene, "--lidar-range", "-5"), "--lidar-range -5: give more than 0"),
        ((short_scene, "--lidar-range", "500"), "lidar.range: Input should be less than or equal to 300"),
        ((short_scene, "--config", tmp_path / "nope.yaml"), "nope.yaml: config file not found"),
    ]:
        done = _cli(*args, "--out", out, "--quiet")
        assert done.returncode == 2, done.stderr
        assert expected in done.stderr and "Traceback" not in done.stderr
        assert done.stderr.strip().count("\n") == 0
    assert json.loads((out / "metrics.json").read_text()) == {"earlier": True}


def test_an_unwritable_out_is_refused_before_anything_is_simulated(short_scene, tmp_path):
    (tmp_path / "a_file").write_text("")
    before = sorted(tmp_path.rglob("*"))
    for out, expected in [("/proc/ladfn/results", "cannot be written"), (tmp_path / "a_file" / "sub", "is a file"),
                          (tmp_path / "a_file", "is a file")]:
        start = time.perf_counter()
        done = _cli(short_scene, "--out", out, "--quiet")
        assert time.perf_counter() - start < 5.0, "refused only after simulating"
        assert done.returncode == 2 and expected in done.stderr and str(out) in done.stderr, done.stderr
        assert done.stderr.strip().count("\n") == 0
    assert sorted(tmp_path.rglob("*")) == before, "nothing made on disk"


def test_a_finished_result_is_refused_without_overwrite(short_scene, tmp_path):
    out = tmp_path / "kept"
    out.mkdir()
    (out / "metrics.json").write_text('{"earlier": true}')
    done = _cli(short_scene, "--out", out, "--quiet")
    assert done.returncode == 2 and "--overwrite" in done.stderr and done.stderr.strip().count("\n") == 0
    assert json.loads((out / "metrics.json").read_text()) == {"earlier": True}


INTERRUPTS = 20  # the CLI's status after Ctrl-C / SIGTERM must not depend on when it lands, nor on load


def test_an_interrupted_run_exits_130_in_one_line_every_time_under_load_and_leaves_the_earlier_result(tmp_path):
    """Twenty interrupts, SIGINT and SIGTERM, at seeded moments 0-4 s after the handlers are in
    place — the imports, the world, SUMO's start and the first ticks — two runs at a time beside
    a busy process: every one ends with status 130 and one line, no staging folder, the earlier
    result kept. (An interrupt landing in an import once ended the run as death by SIGINT:
    errors.interrupted.)"""
    from concurrent.futures import ThreadPoolExecutor

    straight_network(tmp_path, length=420.0)
    routes(tmp_path, "", run_length=350.0)  # about 45 s to drive: still running when interrupted
    scene = write_sumocfg(tmp_path, "n.net.xml", "r.rou.xml")
    outs = [tmp_path / "results" / name for name in ("kept_a", "kept_b")]
    for out in outs:
        out.mkdir(parents=True)
        (out / "metrics.json").write_text('{"earlier": true}')
    delays = np.random.default_rng(0).uniform(0.0, 4.0, INTERRUPTS)

    def interrupt(out, signum, delay: float) -> tuple:
        run = subprocess.Popen([sys.executable, "-m", "ladfn_sumo.run", str(scene), "--out", str(out), "--overwrite",
                                "--quiet"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=ROOT)
        _wait_for_handler(run, signal.SIGTERM)
        time.sleep(delay)
        alive = run.poll() is None
        run.send_signal(signum)
        _, stderr = run.communicate(timeout=60)
        return signum.name, round(float(delay), 2), alive, run.returncode, stderr.strip()

    busy = subprocess.Popen([sys.executable, "-c", "while True: pass"])
    seen = []
    try:
        with ThreadPoolExecutor(2) as pool:
            for k in range(0, INTERRUPTS, 2):
                seen += pool.map(interrupt, outs, (signal.SIGINT, signal.SIGTERM), delays[k:k + 2])
    finally:
        busy.kill()
    wrong = [s for s in seen if not s[2] or s[3] != 130 or not s[4].startswith("interrupted:") or "\n" in s[4]]
    assert not wrong, wrong
    assert sorted(p.name for p in (tmp_path / "results").iterdir()) == ["kept_a", "kept_b"], "a staging folder was left"
    for out in outs:
        assert sorted(p.name for p in out.iterdir()) == ["metrics.json"]
        assert json.loads((out / "metrics.json").read_text()) == {"earlier": True}


def _wait_for_handler(process: subprocess.Popen, signum: int, timeout: float = 30.0) -> None:
    """Until ``process`` catches ``signum`` (its bit in /proc's SigCgt): errors.interruptible has run."""
    stop = time.monotonic() + timeout
    while time.monotonic() < stop:
        for line in open(f"/proc/{process.pid}/status"):
            if line.startswith("SigCgt:") and int(line.split()[1], 16) >> (signum - 1) & 1:
                return
        time.sleep(0.005)
    raise AssertionError(f"no handler for {signal.Signals(signum).name} after {timeout:g} s")


def test_a_reader_that_goes_away_ends_the_run_quietly_as_sigpipe_would(short_scene, tmp_path):
    out = tmp_path / "kept"
    out.mkdir()
    (out / "metrics.json").write_text('{"earlier": true}')
    run = subprocess.Popen([sys.executable, "-m", "ladfn_sumo.run", str(short_scene), "--out", str(out), "--overwrite",
                            "--record", str(tmp_path / "rec")], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           cwd=ROOT)
    run.stdout.close()  # `| head -0`: the first line it prints (the recording's size) finds no reader
    stderr = run.communicate(timeout=120)[1].decode()
    assert run.returncode == 141 and stderr == "", stderr
    assert json.loads((out / "metrics.json").read_text()) == {"earlier": True}


def test_yaml_config_with_a_misspelled_key_is_refused(short_scene, tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("lidar:\n  rnage: 50\n")
    done = _cli(short_scene, "--config", bad, "--quiet", "--out", tmp_path / "x")
    assert done.returncode == 2 and "lidar.rnage" in done.stderr
    bad.write_text("wheels:\n  rate: 0\n")  # a sensor's setting out of range: one line naming the key
    done = _cli(short_scene, "--config", bad, "--quiet", "--out", tmp_path / "x")
    assert done.returncode == 2 and done.stderr.count("\n") == 1 and "wheels.rate" in done.stderr
    assert not (tmp_path / "x").exists()


def test_a_flag_on_top_of_a_config_file_keeps_the_files_other_keys_of_that_section(tmp_path):
    """--odometry sets odometry.loam.imu; a file's odometry.loam.motion_window stays beside it."""
    from ladfn_sumo.config import load_config
    from ladfn_sumo.odometry.base import estimator_settings

    (tmp_path / "f.yaml").write_text("odometry: {loam: {motion_window: 5, imu: off}}\nlidar: {range: 50}\n")
    config = load_config(tmp_path / "f.yaml", {"odometry": estimator_settings("loam"), "lidar": {"noise_std": 0.0}})
    assert config.odometry.loam.motion_window == 5 and config.odometry.loam.imu == "graph"
    assert config.lidar.range == 50 and config.lidar.noise_std == 0.0


def test_help_has_examples():
    done = _cli("--help")
    assert done.returncode == 0 and "examples:" in done.stdout and "--lidar-range" in done.stdout
    for said in ("Vanilla Stanley", "PPO planner", "the seed (--seed) controls", "ladfn.run_length", "run.goal_margin",
                 "ladfn.speed", "KISS", "--overwrite"):
        assert said in done.stdout, said


@pytest.mark.parametrize("scene", ["scene2", "scene3", "scene5"])  # the rebuilt scenes with vans
def test_the_shipped_planner_drives_the_traffic_scenes_to_the_goal(tmp_path, scene):
    """The planner's MDP success does not guarantee the loop's (docs/planner.md:
    a safety-masked model wins the MDP and collides in scenes 3 and 5, a kickstarted one in
    scene 2), so the shipped model is held to the three scenes with traffic, whole runs."""
    m = _run(ROOT / "scenarios" / f"{scene}.sumocfg", tmp_path / scene, "--method", "ladfn")
    assert m["end_reason"] == "goal" and not m["collision"]


@pytest.mark.parametrize("tool, args, expected", [
    ("train_planner.py", ["--timesteps", "0"], "--timesteps 0"),
    ("eval_planner.py", ["--model", "no_such_model.zip"], "no_such_model.zip: no such model file"),
    ("eval_planner.py", ["--closed-loop", "--policies", "bogus"], "--policies bogus: not one of PPO"),
    ("eval_planner.py", ["--closed-loop", "--count", "0"], "--count 0"),
    ("preview_world.py", ["no_such.sumocfg"], "no_such.sumocfg"),
    ("reproduce_paper.py", ["--jobs", "0"], "--jobs 0"),
    ("generate_scenes.py", ["--paper", "--install"], "exists; pass --overwrite to replace the shipped scenes"),
    ("turn_cost.py", ["no_such_sweep"], "no_such_sweep: no run folders with trace.csv"),
    ("lane_changes.py", ["no_such_run", "--fcd", "no_such.xml"], "--fcd no_such.xml: no such file"),
    ("generate_scenes.py", ["--install", "--seed", "0", "--count", "2"], "give --paper --install, without --out"),
    ("reproduce_paper.py", ["--address", "10.0.0.1:6379"], "--address is for --backend ray"),
])
def test_every_tool_refuses_bad_input_with_one_line_and_exit_2(tool, args, expected):
    done = subprocess.run([sys.executable, str(ROOT / "tools" / tool), *args], capture_output=True, text=True, cwd=ROOT)
    assert done.returncode == 2 and expected in done.stderr, done.stderr
    assert done.stderr.strip().count("\n") == 0 and "Traceback" not in done.stderr


def _walled_scene(tmp_path, shape):
    straight_network(tmp_path, length=140.0)
    routes(tmp_path, "", run_length=60.0)
    (tmp_path / "w.poly.xml").write_text(
        f'<additional><poly id="wall" type="building" shape="{shape}"><param key="height" value="8"/></poly>'
        '</additional>')
    return write_sumocfg(tmp_path, "n.net.xml", "r.rou.xml", "w.poly.xml")


def test_driving_into_a_building_ends_the_run_with_a_static_collision(tmp_path):
    """A building drawn across the ego's lane (kept as drawn): the run ends where the true box meets it.
    The pose comes from the truth: a wall ahead and nothing else is a degenerate scene for
    the odometry (with the 3-sweep guess loam slides off the road before reaching it)."""
    scene = _walled_scene(tmp_path, "55,-1.5 65,-1.5 65,1.5 55,1.5")
    (tmp_path / "keep.yaml").write_text("world: {overlaps: keep}\n")
    m = _run(scene, tmp_path / "out", "--method", "stanley", "--odometry", "oracle", "--config",
             str(tmp_path / "keep.yaml"))
    assert m["end_reason"] == "collision_static" and m["collision"] is True
    assert m["collided_with"] == "building wall" and m["world_overlaps"] == 1
    assert 32.0 < m["distance_m"] < 38.0  # the front from x = 20 (SUMO's departPos) to the wall at 55


def test_a_building_drawn_onto_the_road_is_clipped_with_a_warning_and_the_run_goes_on(tmp_path, caplog):
    scene = _walled_scene(tmp_path, "40,3 70,3 70,12 40,12")  # 2.25 m over the left lane's edge
    with caplog.at_level("WARNING"):
        m = _run(scene, tmp_path / "out", "--method", "stanley")
    assert m["end_reason"] == "goal" and m["world_overlaps"] == 1 and m["collided_with"] is None
    assert any("polygon 'wall' (building) overlaps the drivable road by 67.5 m^2; clipped" in r.getMessage()
               for r in caplog.records)


def test_an_interrupt_inside_compiled_code_counts_as_an_interrupt():
    from ladfn_sumo.errors import caused_by_interrupt

    try:
        try:
            raise KeyboardInterrupt
        except KeyboardInterrupt as inner:
            raise SystemError("returned a result with an exception set") from inner
    except SystemError as err:
        assert caused_by_interrupt(err)
    assert not caused_by_interrupt(ValueError("a crash"))


def test_a_ctrl_c_a_library_swallowed_still_stops_the_run():
    # trimesh wraps its optional imports in `except BaseException`: a Ctrl-C landing there is caught and
    # lost; the handler remembers it, and the loop's check a tick raises it again
    script = ("import os, signal\n"
              "from ladfn_sumo.errors import check_interrupt, interruptible\n"
              "interruptible()\n"
              "check_interrupt()  # nothing came yet: nothing raised\n"
              "try:\n"
              "    os.kill(os.getpid(), signal.SIGINT)\n"
              "except BaseException:\n"
              "    pass\n"
              "try:\n"
              "    check_interrupt()\n"
              "except KeyboardInterrupt:\n"
              "    raise SystemExit(130)\n"
              "raise SystemExit(0)\n")
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, cwd=ROOT)
    assert done.returncode == 130, done.stderr
