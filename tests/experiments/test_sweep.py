"""The comparison sweep: aggregation on a hand-made results.csv, the figure writer,
resume logic, and a --quick sweep end to end on a tiny scene."""

from __future__ import annotations

import csv
import json
import re
import subprocess
import sys

import numpy as np
import pytest
from conftest import ROOT, routes, straight_network, write_sumocfg

from ladfn_sumo.errors import ConfigError, LadfnError
from ladfn_sumo.experiments import sweep
from ladfn_sumo.experiments.plots import comparison_figure


def _rows():
    rows = []
    for seed, (stanley, ladfn) in enumerate([(2.0, 1.0), (4.0, 1.0), (3.0, 1.0)]):
        for label, value, collided in (("Vanilla Stanley + F", stanley, seed == 0), ("LADFN + F", ladfn, False)):
            method, filtered = sweep.METHODS[label]
            rows.append({"scene": "sceneX", "label": label, "method": method, "filter": filtered, "lidar_range_m": 45.0,
                         "seed": seed, "odometry": "loam", "avg_drift_m": value, "final_drift_m": 2 * value,
                         "yaw_offset_deg": 0.5 * value, "ape_rmse_m": value, "distance_m": 100.0,
                         "collision": collided, "end_reason": "collision" if collided else "goal", "duration_s": 12.0})
    return rows


def test_aggregation_means_stds_and_ratios(tmp_path):
    sweep.write_csv(_rows(), tmp_path / "results.csv")
    rows = sweep.read_csv(tmp_path / "results.csv")
    summary = sweep.summarise(rows)
    stanley = summary[("sceneX", "Vanilla Stanley + F", 45.0)]
    assert stanley["avg_drift_m"] == pytest.approx((3.0, (2 / 3) ** 0.5))
    assert stanley["collisions"] == 1 and stanley["runs"] == 3
    ratio = sweep.ratios(summary)[("sceneX", 45.0, "+F")]
    assert ratio["avg_drift_m"] == pytest.approx(3.0) and ratio["final_drift_m"] == pytest.approx(3.0)
    table = sweep.summary_markdown(summary, sweep.ratios(summary))
    assert "| sceneX | Vanilla Stanley + F | 45 m | 3.00 ± 0.82" in table and "| 3.00x |" in table


def test_departures_are_counted_beside_collisions_and_the_new_columns_read_back(tmp_path):
    rows = _rows()
    rows[1].update(end_reason="road departure", collided_with=None, world_overlaps=2, ape_xy_rmse_m=0.5)
    rows[0].update(collided_with="vehicle van0", world_overlaps=2, ape_xy_rmse_m=1.5)
    sweep.write_csv(rows, tmp_path / "results.csv")
    back = sweep.read_csv(tmp_path / "results.csv")
    assert back[0]["collided_with"] == "vehicle van0" and back[1]["collided_with"] is None
    assert back[0]["world_overlaps"] == 2 and back[1]["ape_xy_rmse_m"] == 0.5 and np.isnan(back[2]["ape_xy_rmse_m"])
    summary = sweep.summarise(back)
    assert summary[("sceneX", "LADFN + F", 45.0)]["departures"] == 1
    assert summary[("sceneX", "Vanilla Stanley + F", 45.0)]["departures"] == 0
    table = sweep.summary_markdown(summary, sweep.ratios(summary))
    assert "| 0/3 | 1/3 |" in table  # LADFN + F: no collision, a departure


def test_the_figure_hatches_collisions_and_departures_differently():
    from ladfn_sumo.experiments.plots import _hatch

    assert _hatch({"collisions": 1, "departures": 0}) == "///" and _hatch({"collisions": 0, "departures": 2}) == "..."
    assert _hatch({"collisions": 1, "departures": 1}) == "///..." and _hatch({"collisions": 0, "departures": 0}) is None


def test_figure_writer_makes_png_and_pdf(tmp_path):
    summary = sweep.summarise(_rows())
    comparison_figure(tmp_path / "fig.png", summary, ["Vanilla Stanley + F", "LADFN + F"], [45.0, 50.0])
    assert (tmp_path / "fig.png").stat().st_size > 10_000 and (tmp_path / "fig.pdf").is_file()
    import matplotlib.image

    comparison_figure(tmp_path / "titled.png", summary, ["Vanilla Stanley + F", "LADFN + F"], [45.0, 50.0],
                      "drift as kiss measured loam's drives")
    plain, titled = matplotlib.image.imread(tmp_path / "fig.png"), matplotlib.image.imread(tmp_path / "titled.png")
    assert plain.shape == titled.shape and (plain[:25] != titled[:25]).any()  # the title in the top strip


@pytest.fixture(scope="module")
def quick_sweep(tmp_path_factory):
    """``--quick`` on a tiny straight road outside the project: four runs (two methods x the
    two default estimators), made once for the tests that read them."""
    folder = tmp_path_factory.mktemp("quick")
    scenes = folder / "scene"
    scenes.mkdir()
    straight_network(scenes, length=120.0)
    routes(scenes, '<vehicle id="car" type="car" route="r" depart="0" departPos="28" departLane="2" '
           'departSpeed="0"/>', run_length=30.0)
    scene = write_sumocfg(scenes, "n.net.xml", "r.rou.xml", name="tiny")
    out = folder / "sweep"
    command = [sys.executable, str(ROOT / "tools" / "reproduce_paper.py"), "--quick", "--scenes", str(scene),
               "--out", str(out), "--jobs", "2"]
    first = subprocess.run(command, capture_output=True, text=True)
    assert first.returncode == 0, first.stderr[-2000:]
    return scene, out, command, first.stdout


@pytest.mark.xdist_group("quick_sweep")
def test_quick_sweep_end_to_end_then_resume_does_nothing(quick_sweep):
    scene, out, command, stdout = quick_sweep
    assert "4 runs, 0 already done, 4 to run" in stdout  # two methods x the two default estimators
    with open(out / "results.csv") as handle:
        rows = list(csv.DictReader(handle))
    assert {r["label"] for r in rows} == {"Vanilla Stanley + F", "LADFN + F"}
    assert {r["odometry"] for r in rows} == {"loam", "loam-lidar"}  # with the IMU, and the paper's, LIDAR-only
    assert all(r["end_reason"] == "goal" for r in rows)
    summary = (out / "summary.md").read_text()
    assert "| loam | +F | 1 |" in summary and "| loam-lidar | +F | 1 |" in summary and "## loam-lidar" in summary
    assert (out / "comparison.png").is_file() and (out / "comparison_loam-lidar.png").is_file()
    assert (out / "tiny" / "loam-lidar").is_dir() and "Stanley / LADFN" in summary
    stamps = {p: p.stat().st_mtime_ns for p in out.rglob("metrics.json")}
    second = subprocess.run(command, capture_output=True, text=True)
    assert second.returncode == 0 and "4 runs, 4 already done, 0 to run" in second.stdout
    assert stamps == {p: p.stat().st_mtime_ns for p in out.rglob("metrics.json")}


@pytest.mark.xdist_group("quick_sweep")
def test_ray_sweep_on_a_two_node_cluster_writes_on_the_driver_like_local(quick_sweep, tmp_path):
    """Two Ray nodes on this machine; the driver runs in a folder of its own and the scene
    lives outside the project, so nothing but the task's return can bring a run back. The
    local backend's runs of the same jobs are the quick sweep's."""
    ray = pytest.importorskip("ray")
    from ray.cluster_utils import Cluster

    scene, local, _, _ = quick_sweep
    driver = tmp_path / "driver"
    driver.mkdir()
    cluster = Cluster(initialize_head=True, connect=False,
                      head_node_args={"num_cpus": 1, "object_store_memory": 100 * 2**20})
    cluster.add_node(num_cpus=1, object_store_memory=100 * 2**20)
    try:
        cluster.wait_for_nodes()
        out = tmp_path / "ray"
        command = [sys.executable, str(ROOT / "tools" / "reproduce_paper.py"), "--quick", "--scenes", str(scene),
                   "--odometry", "loam", "--out", str(out), "--backend", "ray", "--address", cluster.address]
        first = subprocess.run(command, capture_output=True, text=True, cwd=driver)  # two runs: one a node
        assert first.returncode == 0, first.stderr[-3000:]
        assert "2 runs, 0 already done, 2 to run on Ray" in first.stdout
        assert "2 runs on 2 Ray nodes" in first.stdout, first.stdout
        assert not list(driver.iterdir()), "the driver's working folder stays untouched"
        runs = sorted(p.relative_to(out) for p in (out / "tiny").rglob("*") if p.is_file())
        assert runs == sorted(p.relative_to(local) for p in (local / "tiny" / "loam").rglob("*") if p.is_file())
        for name in runs:  # the same bytes as the local backend's, wall times aside
            if name.name != "timing.json":
                assert (out / name).read_bytes() == (local / name).read_bytes(), name
        with open(out / "results.csv") as ray_rows, open(local / "results.csv") as local_rows:
            assert list(csv.DictReader(ray_rows)) == [r for r in csv.DictReader(local_rows) if r["odometry"] == "loam"]
        # resuming is the driver's, before any backend (test_quick_sweep_end_to_end_then_resume_does_nothing)
    finally:
        cluster.shutdown()
        ray.shutdown()


def test_a_sweep_stopped_by_sigterm_keeps_its_finished_runs_and_resumes(tmp_path):
    import signal
    import time

    straight_network(tmp_path, length=120.0)
    routes(tmp_path, "", run_length=30.0)
    scene = write_sumocfg(tmp_path, "n.net.xml", "r.rou.xml", name="tiny")
    out = tmp_path / "sweep"
    command = [sys.executable, str(ROOT / "tools" / "reproduce_paper.py"), "--scenes", str(scene), "--seeds", "2",
               "--methods", "Vanilla Stanley", "--ranges", "45", "--odometry", "loam", "--jobs", "1", "--out", str(out),
               "--record", str(tmp_path / "rec")]  # and each run's recording, staged like its results
    sweep_run = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 300
    while not list(out.rglob("metrics.json")) and time.monotonic() < deadline:  # the first run finished
        time.sleep(0.2)
    time.sleep(2.0)  # the driver has its result; the second run (a new process: imports, world, SUMO) is starting
    sweep_run.send_signal(signal.SIGTERM)
    _, stderr = sweep_run.communicate(timeout=60)
    assert sweep_run.returncode == 130, stderr
    # one line; the driver may not have heard of the finished run yet on a loaded machine (0 of 2), its files are kept
    assert re.match(r"interrupted: after [01] of 2 runs; the finished ones are kept", stderr.strip().splitlines()[-1])
    assert len(list(out.rglob("metrics.json"))) == 1
    assert not [p for p in out.rglob(".*") if p.is_dir()], "a staging folder was left"
    assert len(list((tmp_path / "rec").rglob("meta.json"))) == 1
    assert not [p for p in (tmp_path / "rec").rglob(".*") if p.is_dir()], "a recording's staging folder was left"
    resumed = subprocess.run(command, capture_output=True, text=True)
    assert resumed.returncode == 0 and "2 runs, 1 already done, 1 to run" in resumed.stdout, resumed.stderr[-2000:]
    assert "recording the runs to do into" in resumed.stdout
    assert len(list(out.rglob("metrics.json"))) == 2
    for metrics in out.rglob("metrics.json"):  # each run's recording: its sweeps and its own true poses
        recording = tmp_path / "rec" / metrics.parent.relative_to(out)
        assert len(list((recording / "sweeps").glob("*.ply"))) == json.loads(metrics.read_text())["ticks"]
        assert (recording / "gt.tum").read_bytes() == (metrics.parent / "gt.tum").read_bytes()


def test_paired_ratios_and_their_bootstrap_interval():
    rows = _rows()  # one scene: Stanley + F 2, 4, 3 m against LADFN + F 1 m, seed by seed; seed 0's Stanley collided
    # the pair whose Stanley run was cut short by its collision is left out: it drifted over a shorter road
    assert np.exp(sweep.paired_log_ratios(rows)[("sceneX", "+F")]) == pytest.approx([4.0, 3.0])
    for row in rows:
        row["end_reason"], row["collision"] = "goal", False
    logs = sweep.paired_log_ratios(rows)[("sceneX", "+F")]
    assert np.exp(logs) == pytest.approx([2.0, 4.0, 3.0])
    ratio, low, high = sweep.bootstrap_ratio([[v] for v in logs])
    assert ratio == pytest.approx(24 ** (1 / 3)) and 2.0 <= low < ratio < high <= 4.0
    assert sweep.bootstrap_ratio([[v] for v in logs]) == (ratio, low, high)  # seeded
    # a family: scenes are the units; one scene where LADFN always loses pulls the interval below 1
    family = [[np.log(2.0)] * 3, [np.log(1.5)] * 3, [np.log(0.5)] * 3]
    ratio, low, high = sweep.bootstrap_ratio(family)
    assert ratio == pytest.approx(1.5 ** (1 / 3)) and low < 1.0 < high
    table = sweep.paired_markdown(rows)
    assert "| sceneX | +F | 3 | 2.88x [" in table


def test_a_sweeps_settings_lie_under_each_runs_own(tmp_path):
    """``--config``: the file's settings reach every run, nested sections merged with the job's
    estimator (the file's loam motion window kept beside the job's IMU), the job's method, seed and
    range on top of the file's."""
    (tmp_path / "variant.yaml").write_text("# a variant\nplanner: {start_hold: 0.0}\nrun: {method: stanley, seed: 9}\n"
                                           "odometry: {loam: {motion_window: 5, imu: off}}\n")
    settings = sweep.read_settings(tmp_path / "variant.yaml")
    job = sweep.Job("x.sumocfg", "x", "LADFN + F", 50.0, 2, "loam", settings=settings)
    config = sweep.job_config(job)
    assert config.planner.start_hold == 0.0 and config.odometry.loam.motion_window == 5
    assert config.odometry.loam.imu == "graph" and config.run.method == "ladfn" and config.run.filter
    assert config.run.seed == 2 and config.lidar.range == 50.0
    default = sweep.job_config(sweep.Job("x.sumocfg", "x", "LADFN + F", 50.0, 2, "loam"))
    assert default.planner.start_hold == 4.0 and default.odometry.loam.motion_window == 3
    assert sweep.Job("x.sumocfg", "x", "LADFN", 45.0, 0, "loam", settings=settings).folder == \
        sweep.Job("x.sumocfg", "x", "LADFN", 45.0, 0, "loam").folder  # the folder keeps the settings, not the name
    (tmp_path / "bad.yaml").write_text("planner: {start_hold: -1}\n")
    with pytest.raises(ConfigError, match="bad.yaml: planner.start_hold"):
        sweep.read_settings(tmp_path / "bad.yaml")


def test_a_results_folder_holds_one_set_of_settings(tmp_path):
    settings = "planner:\n  start_hold: 0.0\n"
    out = tmp_path / "variant"
    sweep.claim_settings(out, settings)
    sweep.claim_settings(out, settings)  # the same again: resumes
    assert (out / "settings.yaml").read_text() == settings
    for other in ("planner:\n  start_hold: 1.0\n", ""):
        with pytest.raises(LadfnError, match="settings.yaml"):
            sweep.claim_settings(out, other)
    plain = tmp_path / "plain"
    (plain / "scene" / "loam").mkdir(parents=True)
    (plain / "scene" / "loam" / "metrics.json").write_text("{}")
    sweep.claim_settings(plain, "")  # defaults into a folder of default runs
    with pytest.raises(LadfnError, match="default settings"):
        sweep.claim_settings(plain, settings)
    assert not (plain / "settings.yaml").exists()
