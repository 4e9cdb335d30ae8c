"""With the sprung body, the IMU and loam's use of it off, the loop is the one before them
and before the tick became stages (issue 23): two short closed-loop runs of scene 3 give the
metrics recorded with the code of commit afe57d8 (the first 60 m, seed 0, 45 m, loam)."""

from __future__ import annotations

from dataclasses import replace

import pytest
from conftest import ROOT

from ladfn_sumo.config import load_config
from ladfn_sumo.loop import ClosedLoop
from ladfn_sumo.simulation.scenario import load_scenario

BEFORE = {  # recorded at afe57d8
    ("ladfn", False): {"avg_drift_m": 0.16089922163648115, "final_drift_m": 0.26555314188605716,
                       "yaw_offset_deg": 0.254926220516881, "ape_rmse_m": 0.17485448752002572,
                       "distance_m": 60.82506988552629, "end_reason": "goal", "ticks": 105, "min_gap_m": 1.5,
                       "after_start_final_drift_m": 0.06304967387676676, "yaw_rate_max_deg_s": 27.266},
    ("stanley", True): {"avg_drift_m": 0.12095030775207193, "final_drift_m": 0.22799744608779945,
                        "yaw_offset_deg": 0.19213501520315585, "ape_rmse_m": 0.14033442261109466,
                        "distance_m": 60.36069903993998, "end_reason": "goal", "ticks": 102, "min_gap_m": 1.495,
                        "after_start_final_drift_m": 0.029307925044345498, "yaw_rate_max_deg_s": 0.447},
}


@pytest.mark.parametrize("method, filtered", list(BEFORE))
def test_with_body_and_imu_off_a_short_run_of_scene3_gives_the_metrics_recorded_before(method, filtered):
    config = load_config(None, {"run": {"method": method, "filter": filtered}, "body": {"enabled": False},
                                "imu": {"enabled": False}, "odometry": {"loam": {"imu": "off"}}})
    scenario = replace(load_scenario(ROOT / "scenarios" / "scene3.sumocfg"), run_length=60.0)
    metrics = ClosedLoop(scenario, config).run().metrics
    for key, value in BEFORE[(method, filtered)].items():
        assert metrics[key] == (value if isinstance(value, (str, int)) else pytest.approx(value, rel=1e-6)), key
