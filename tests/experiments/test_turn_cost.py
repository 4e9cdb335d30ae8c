"""tools/turn_cost.py splits a run's heading error into what its turns made and the rest,
and its xy error into what its moves across the road made and the rest."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
from conftest import ROOT

N = 300  # ticks of 0.1 s: 30 s


def _trace(path, rates, errors, y=None, xy=None):
    path.parent.mkdir(parents=True)
    t = 0.1 * np.arange(1, len(rates) + 1)
    y = np.zeros(len(rates)) if y is None else y
    xy = 0.001 * np.arange(len(rates)) if xy is None else xy  # elsewhere the xy error creeps 1 mm a tick
    rows = "\n".join(f"{a:.1f},{b:g},{c:g},{d:g},{e:g}" for a, b, c, d, e in zip(t, rates, errors, y, xy))
    path.write_text("t,yaw_rate_deg_s,yaw_error_deg,y_m,xy_error_m\n" + rows + "\n")


def _lane_change():
    """Y 0 -> 3.5 m over ticks 199-239 (0.875 m/s across), and 0.2 m of xy error made during it."""
    k = np.arange(N)
    y = np.clip(3.5 * (k - 199) / 40, 0.0, 3.5)
    xy = 0.001 * k + np.clip(0.2 * (k - 200) / 40, 0.0, 0.2)
    return y, xy


def _run(sweep, *flags):
    done = subprocess.run([sys.executable, str(ROOT / "tools" / "turn_cost.py"), str(sweep), *flags],
                          capture_output=True, text=True)
    return done


def test_the_error_a_turn_makes_is_counted_near_it_and_drift_elsewhere(tmp_path):
    # 30 s: a turn at 10-11 s that costs 0.5 deg; elsewhere the error creeps 0.002 deg a tick
    rates = np.zeros(N)
    rates[99:110] = 10.0
    errors = 0.002 * np.arange(N)
    errors[105:] += 0.5
    y, xy = _lane_change()
    _trace(tmp_path / "sweep" / "sceneX" / "loam-lidar" / "ladfn" / "r45" / "s0" / "trace.csv", rates, errors, y, xy)
    _trace(tmp_path / "sweep" / "sceneX" / "loam-lidar" / "stanley" / "r45" / "s0" / "trace.csv", np.zeros(N),
           0.002 * np.arange(N))
    _trace(tmp_path / "sweep" / "sceneX" / "loam" / "ladfn" / "r45" / "s0" / "trace.csv", rates,
           0.002 * np.arange(N))  # the same turn with the IMU: it costs nothing
    done = _run(tmp_path / "sweep")
    assert done.returncode == 0, done.stderr
    rows = {line.split("|")[3].strip(): [c.strip() for c in line.split("|")[4:-1]]
            for line in done.stdout.splitlines() if line.startswith("| sceneX | loam-lidar |")}
    # 261 changes from 4 s on; near the turn (9.5-13 s) 36 of them: 36 x 0.002 + the turn's 0.5; elsewhere 225 x 0.002.
    # Across the road: ticks 199-239 move faster than 0.3 m/s, +-1 s around them is 61 changes: 0.2 m + 61 mm;
    # elsewhere 200 x 1 mm; 61 of 261 is 23 % of the time; per second 261 mm in 6.1 s and 200 mm in 20 s;
    # 3.5 m sideways in all and from start to end (one move and a hold)
    assert rows["ladfn"] == ["1", "0.572", "0.450", "14 %", "1.098", "0.2610", "0.2000", "23 %", "42.79 / 10.00",
                             "3.5 / 3.5"]
    assert rows["stanley"] == ["1", "0.000", "0.522", "0 %", "0.598", "0.0000", "0.2610", "0 %", "- / 10.00",
                               "0.0 / 0.0"]
    with_imu = next(line for line in done.stdout.splitlines() if line.startswith("| sceneX | loam | ladfn |"))
    assert [c.strip() for c in with_imu.split("|")[4:-1]] == ["1", "0.072", "0.450", "14 %", "0.598", "0.0000",
                                                              "0.2610", "0 %", "- / 10.00", "0.0 / 0.0"]


def test_weaving_travels_further_than_it_ends_up(tmp_path):
    # out 2 m and back, then 3.5 m out: 7.5 m sideways in all, 3.5 m from where it began
    k = np.arange(N)
    y = np.interp(k, [0, 60, 90, 120, 150, 200, 240, N], [0, 0, 2, 2, 0, 0, 3.5, 3.5])
    _trace(tmp_path / "sweep" / "sceneX" / "loam" / "ladfn" / "r45" / "s0" / "trace.csv", np.zeros(N),
           np.zeros(N), y)
    done = _run(tmp_path / "sweep")
    assert done.returncode == 0, done.stderr
    row = next(line for line in done.stdout.splitlines() if line.startswith("| sceneX | loam | ladfn |"))
    assert row.split("|")[-2].strip() == "7.5 / 3.5"


def test_group_merges_scenes_by_the_regex_and_a_bad_one_is_refused(tmp_path):
    for scene in ("f14-16_none_g000", "f22-24_none_g001", "f14-16_beside_g000"):
        _trace(tmp_path / "map" / scene / "loam" / "stanley" / "r45" / "s0" / "trace.csv", np.zeros(N),
               0.002 * np.arange(N))
    done = _run(tmp_path / "map", "--group", "_(none|beside|between)_")
    assert done.returncode == 0, done.stderr
    runs = {line.split("|")[1].strip(): line.split("|")[4].strip() for line in done.stdout.splitlines()
            if "| loam | stanley |" in line}
    assert runs == {"none": "2", "beside": "1", "all 2 groups": "3"}
    bad = _run(tmp_path / "map", "--group", "(")
    assert bad.returncode == 2 and len(bad.stderr.strip().splitlines()) == 1 and "--group" in bad.stderr


def test_arrival_splits_each_pair_where_ladfn_settles_in_its_final_lane(tmp_path):
    # LADFN moves 0 -> 3.5 m over ticks 199-239 and is within 0.5 m of 3.5 m from tick 234 (23.5 s) on; by then it has
    # made 1 mm of xy error a tick (0.234 m), after it 0.5 mm (5 mm/s); Stanley 2 mm a tick throughout (0.468 m,
    # 20 mm/s)
    k = np.arange(N)
    y, _ = _lane_change()
    for scene, ending in (("sceneX", "goal"), ("sceneY", "road departure")):
        runs = tmp_path / "sweep" / scene / "loam"
        _trace(runs / "ladfn" / "r45" / "s0" / "trace.csv", np.zeros(N), np.zeros(N), y,
               0.001 * np.minimum(k, 234) + 0.0005 * np.maximum(k - 234, 0))
        _trace(runs / "stanley" / "r45" / "s0" / "trace.csv", np.zeros(N), np.zeros(N), np.zeros(N), 0.002 * k)
        for method in ("ladfn", "stanley"):
            (runs / method / "r45" / "s0" / "metrics.json").write_text('{"end_reason": "%s"}' % ending)
    done = _run(tmp_path / "sweep", "--arrival")
    assert done.returncode == 0, done.stderr
    rows = [line for line in done.stdout.split("From LADFN's arrival")[1].splitlines()
            if line.startswith(("| sceneX", "| sceneY"))]
    assert rows == ["| sceneX | loam | no filter | 1 | 23.5 / 30.0 | 0.468 / 0.234 | 20.00 / 5.00 |"]  # Y departed
