"""Drift metrics on hand-made trajectories, and our APE against evo's own."""

from __future__ import annotations

import math

import numpy as np
import pytest
from evo.core import metrics as evo_metrics
from evo.core.trajectory import Plane
from evo.tools import file_interface

from ladfn_sumo.experiments.outputs import read_tum, tum_text, write_atomic
from ladfn_sumo.geometry import planar_pose
from ladfn_sumo.metrics import after_start, drift_metrics, path_length


def _line(n: int = 50, step: float = 1.0) -> np.ndarray:
    return np.stack([planar_pose(k * step, 0.0, 0.0) for k in range(n)])


def test_a_constant_offset_gives_that_drift():
    gt = _line()
    est = gt.copy()
    est[:, 0, 3] += 0.3
    est[:, 1, 3] -= 0.4
    m = drift_metrics(gt, est)
    assert m.avg_drift_m == pytest.approx(0.5)
    assert m.final_drift_m == pytest.approx(0.5)
    assert m.distance_m == pytest.approx(49.0)
    assert m.yaw_offset_deg == pytest.approx(0.0, abs=1e-9)


def test_a_final_yaw_gives_that_offset_wrapped():
    gt = _line()
    est = gt.copy()
    est[-1] = planar_pose(*gt[-1, :2, 3], math.radians(-179.0))
    gt[-1] = planar_pose(*gt[-1, :2, 3], math.radians(179.0))
    assert drift_metrics(gt, est).yaw_offset_deg == pytest.approx(2.0)


def test_drift_growing_linearly_averages_to_half_the_final():
    gt = _line(101)
    est = gt.copy()
    est[:, 1, 3] = np.linspace(0.0, 2.0, 101)
    m = drift_metrics(gt, est)
    assert m.final_drift_m == pytest.approx(2.0)
    assert m.avg_drift_m == pytest.approx(1.0)


def test_ape_rmse_equals_evo(tmp_path):
    rng = np.random.default_rng(0)
    gt = _line(80, 0.8)
    est = np.stack([planar_pose(p[0, 3] + rng.normal(0, 0.2), p[1, 3] + rng.normal(0, 0.2), rng.normal(0, 0.02),
                                rng.normal(0, 0.05)) for p in gt])
    times = np.arange(80) * 0.1
    write_atomic(tmp_path / "gt.tum", tum_text(times, gt))
    write_atomic(tmp_path / "est.tum", tum_text(times, est))
    ref = file_interface.read_tum_trajectory_file(str(tmp_path / "gt.tum"))
    traj = file_interface.read_tum_trajectory_file(str(tmp_path / "est.tum"))
    ape = evo_metrics.APE(evo_metrics.PoseRelation.translation_part)
    ape.process_data((ref, traj))
    evo_rmse = ape.get_statistic(evo_metrics.StatisticsType.rmse)
    assert drift_metrics(gt, est).ape_rmse_m == pytest.approx(evo_rmse, rel=1e-9)
    for path in (ref, traj):  # what evo_ape tum gt.tum est.tum --project_to_plane xy does
        path.project(Plane.XY)
    ape.process_data((ref, traj))
    evo_xy = ape.get_statistic(evo_metrics.StatisticsType.rmse)
    assert drift_metrics(gt, est).ape_xy_rmse_m == pytest.approx(evo_xy, rel=1e-9)
    assert evo_xy < evo_rmse  # the estimate's height noise is gone
    _, back = read_tum(tmp_path / "est.tum")
    np.testing.assert_allclose(back, est, atol=1e-8)


def test_path_length_and_mismatched_lengths():
    assert path_length(_line(5, 2.0))[-1] == pytest.approx(8.0)
    with pytest.raises(ValueError, match="differ in length"):
        drift_metrics(_line(5), _line(4))


def test_after_start_removes_the_error_made_in_the_start():
    # the estimate loses 0.5 m and 2 degrees in the first second, then tracks the motion exactly:
    # the paper's metrics carry that error through the run, the after-start metrics see none
    times = np.arange(100) * 0.1
    gt = np.stack([planar_pose(0.8 * k, 0.0, 0.0) for k in range(100)])
    start = planar_pose(0.0, 0.5, math.radians(2.0))
    est = np.stack([start @ g if k >= 10 else planar_pose(0.8 * k, 0.05 * k, math.radians(0.2 * k))
                    for k, g in enumerate(gt)])
    assert drift_metrics(gt, est).final_drift_m > 2.0
    later = after_start(gt, est, times, start=1.0)
    assert later.final_drift_m == pytest.approx(0.0, abs=1e-9) and later.yaw_offset_deg == pytest.approx(0.0, abs=1e-9)
    assert later.distance_m == pytest.approx(0.8 * 89)
    # drift after the start counts from there: an extra 1 m sideways at the end is 1 m
    est[-1, 1, 3] += 1.0
    assert after_start(gt, est, times, start=1.0).final_drift_m == pytest.approx(1.0, rel=1e-2)
    assert after_start(gt, est, times, start=20.0) is None
    # on the run's clock, not from the first pose: the loop's first pose is one tick after rest
    assert after_start(gt, est, times + 0.1, start=1.1).distance_m == pytest.approx(0.8 * 89)
