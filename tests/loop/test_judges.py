"""Judging estimators: they register exactly the driving estimator's sweeps and never steer —
the drive is the same run with and without them, a judge that is the driver's own estimator
reproduces its trajectory to the byte, and each judge's figures reach the run's files, the
sweep's rows and its summary."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest
from conftest import routes, straight_network, write_sumocfg

from ladfn_sumo.errors import ConfigError
from ladfn_sumo.experiments import sweep
from ladfn_sumo.experiments.outputs import read_tum
from ladfn_sumo.recording.replay import replay
from ladfn_sumo.run import main as run_main


@pytest.fixture
def scene(tmp_path):
    """A 140 m road with buildings on the left, 30 m to drive, a car alongside."""
    straight_network(tmp_path, length=140.0)
    routes(tmp_path, '<vehicle id="car" type="car" route="r" depart="0" departPos="24" departLane="0" '
           'departSpeed="0"/>', run_length=30.0)
    (tmp_path / "p.poly.xml").write_text(
        '<additional>'
        + "".join(f'<poly id="b{k}" type="building" shape="{x},10 {x + 12},10 {x + 12},22 {x},22">'
                  f'<param key="height" value="{10 + 3 * k}"/></poly>' for k, x in enumerate(range(0, 130, 18)))
        + "</additional>")
    return write_sumocfg(tmp_path, "n.net.xml", "r.rou.xml", "p.poly.xml")


def test_judges_leave_the_drive_as_it_is_and_the_drivers_own_estimator_as_judge_is_the_estimate(scene, tmp_path):
    plain, judged = tmp_path / "plain", tmp_path / "judged"
    run_main([str(scene), "--out", str(plain), "--quiet", "--filter"])
    run_main([str(scene), "--out", str(judged), "--quiet", "--filter", "--judge", "loam-lidar", "loam", "kiss",
              "--record", str(tmp_path / "rec")])
    for name in ("gt.tum", "est.tum", "map.ply"):
        assert (plain / name).read_bytes() == (judged / name).read_bytes(), name
    assert (judged / "est_loam.tum").read_bytes() == (judged / "est.tum").read_bytes()  # the driver's, once
    # KISS-ICP registered exactly the sweeps the driver got (+F: filtered), as replaying the recording shows
    times, poses, _ = replay(tmp_path / "rec", "kiss", drop_vehicles=True)
    judged_times, judged_poses = read_tum(judged / "est_kiss.tum")
    np.testing.assert_allclose(judged_times, times, atol=1e-9)
    np.testing.assert_allclose(judged_poses, poses, atol=1e-6)
    # the driver's fused graph too, its IMU samples and wheel speeds read back from the recording's files,
    # and the LIDAR-only loam as its judge
    _, fused = replay(tmp_path / "rec", "loam", drop_vehicles=True)[:2]
    np.testing.assert_allclose(read_tum(judged / "est.tum")[1], fused, atol=1e-6)
    _, lidar_only = replay(tmp_path / "rec", "loam-lidar", drop_vehicles=True)[:2]
    np.testing.assert_allclose(read_tum(judged / "est_loam-lidar.tum")[1], lidar_only, atol=1e-6)
    with open(plain / "trace.csv") as a, open(judged / "trace.csv") as b:
        before, after = list(csv.DictReader(a)), list(csv.DictReader(b))
    assert [{k: row[k] for k in before[0]} for row in after] == before  # the drive's columns unchanged
    assert after[-1]["xy_error_loam_m"] == after[-1]["xy_error_m"] and "xy_error_loam-lidar_m" in after[-1]
    m_plain, m = (json.loads((folder / "metrics.json").read_text()) for folder in (plain, judged))
    assert {k: v for k, v in m.items() if k != "judges"} == m_plain
    assert m["judges"]["loam"]["final_drift_m"] == m["final_drift_m"] and not m["judges"]["loam"]["lost"]
    lidar_only = m["judges"]["loam-lidar"]
    assert lidar_only["avg_drift_m"] > 0 and lidar_only["avg_drift_m"] != m["avg_drift_m"]  # another estimator
    assert (judged / "est_loam-lidar.tum").is_file()
    assert json.loads((judged / "timing.json").read_text())["judges"] > 0  # the judges' cost, a stage of its own


def test_a_judge_is_an_estimator_named_once_and_never_the_truth():
    from ladfn_sumo.config import load_config

    assert load_config(None, {"odometry": {"judges": ["kiss", "loam-lidar"]}}).odometry.judges == ["kiss", "loam-lidar"]
    for judges in (["oracle"], ["kiss", "kiss"], ["bogus"]):
        with pytest.raises(ConfigError, match="odometry.judges"):
            load_config(None, {"odometry": {"judges": judges}})


def test_a_runs_estimator_is_named_in_its_metrics_as_the_cli_named_it():
    """metrics.json's ``odometry`` (results.csv's column, the summaries' rows) is the name the
    run was asked for, for every estimator; loam without the car's IMU is the LIDAR-only one."""
    from ladfn_sumo.config import load_config
    from ladfn_sumo.loop.recorder import estimator_name
    from ladfn_sumo.odometry.names import ESTIMATORS, estimator_settings

    for name in ESTIMATORS:
        assert estimator_name(load_config(None, {"odometry": estimator_settings(name)})) == name
    assert estimator_name(load_config(None, {"odometry": estimator_settings("loam"),
                                             "imu": {"enabled": False}})) == "loam-lidar"


def _row(scene, label, seed, drift, judged):
    method, filtered = sweep.METHODS[label]
    return {"scene": scene, "label": label, "method": method, "filter": filtered, "lidar_range_m": 45.0,
            "seed": seed, "odometry": "loam", "avg_drift_m": drift, "final_drift_m": drift, "distance_m": 100.0,
            "collision": False, "end_reason": "goal", "judge_kiss_avg_drift_m": judged,
            "judge_kiss_final_drift_m": judged, "judge_kiss_yaw_offset_deg": 1.0, "judge_kiss_ape_xy_rmse_m": judged,
            "judge_kiss_lost": False}


def test_a_sweeps_rows_and_summary_carry_each_judges_drift_of_the_same_drives(tmp_path):
    # two scenes: the drive's own ratio 1 in both, KISS-ICP's 2 and 8 (geometric mean 4)
    rows = [_row(scene, label, 0, 0.1, judged) for scene, ratio in (("a", 2.0), ("b", 8.0))
            for label, judged in (("Vanilla Stanley", ratio), ("LADFN", 1.0))]
    sweep.write_csv(rows, tmp_path / "results.csv")
    back = sweep.read_csv(tmp_path / "results.csv")
    assert sweep.judges(back) == ["kiss"] and back[0]["judge_kiss_avg_drift_m"] == 2.0
    assert back[0]["judge_kiss_lost"] is False
    table = sweep.estimators_markdown(back)
    assert "| loam | no filter | 2 | 1.00x [1.00, 1.00] |" in table
    assert "| kiss judging loam | no filter | 2 | 4.00x [2.00, 8.00] | 4.00x [2.00, 8.00] | — |" in table
    assert sweep.read_settings(None, ["kiss"]) == "odometry:\n  judges:\n  - kiss\n"
    own = [{**row, "odometry": "kiss"} for row in back]  # kiss judging kiss's own drives: nothing to show
    assert sweep.judges(own) == [] and sweep.judges(own + back) == ["kiss"]
    from ladfn_sumo.experiments.rendering import Source, paired

    (tmp_path / "sweep").mkdir()
    sweep.write_csv(rows, tmp_path / "sweep" / "results.csv")
    judged = paired(Source(tmp_path), tmp_path / "page.md", "sweep", "loam/kiss")  # the docs' per-scene block
    assert "| a | no filter | 1 | 2.00x |" in judged and "| b | no filter | 1 | 8.00x |" in judged
    assert "| a | no filter | 1 | 1.00x |" in paired(Source(tmp_path), tmp_path / "page.md", "sweep", "loam")
