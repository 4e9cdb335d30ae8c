"""With the sprung body, the IMU and loam's use of it off, the loop is the one before them
and before the tick became stages (issue 23): two short closed-loop runs of scene 3 give the
metrics recorded before (the first 60 m, seed 0, 45 m, the LIDAR-only loam) — a refactor of
the loop must leave them; a change of what the car does records them again, saying why."""

from __future__ import annotations

from dataclasses import replace

import pytest
from conftest import ROOT

from ladfn_sumo.config import load_config
from ladfn_sumo.loop import ClosedLoop
from ladfn_sumo.simulation.scenario import load_scenario

BEFORE = {  # recorded again when the bicycle moved along the step's mean heading and slip, with the traffic's 3 s
    # lane changes (the commit after 2cd6db3; at afe57d8: LADFN 0.1609 m average drift, Stanley + F 0.1210)
    ("ladfn", False): {"avg_drift_m": 0.1968519327793918, "final_drift_m": 0.3864203488114497,
                       "yaw_offset_deg": 0.03200318192536941, "ape_rmse_m": 0.2365436974784168,
                       "distance_m": 61.458744228564534, "end_reason": "goal", "ticks": 101, "min_gap_m": 1.5,
                       "after_start_final_drift_m": 0.18390428887064475, "yaw_rate_max_deg_s": 45.062},
    ("stanley", True): {"avg_drift_m": 0.1518052086264138, "final_drift_m": 0.2989693978459351,
                        "yaw_offset_deg": 0.24671409955561688, "ape_rmse_m": 0.17619686563278775,
                        "distance_m": 60.36069903994, "end_reason": "goal", "ticks": 102, "min_gap_m": 1.495,
                        "after_start_final_drift_m": 0.013386492630023606, "yaw_rate_max_deg_s": 0.544},
}


@pytest.mark.parametrize("method, filtered", list(BEFORE))
def test_with_body_and_imu_off_a_short_run_of_scene3_gives_the_metrics_recorded_before(method, filtered):
    config = load_config(None, {"run": {"method": method, "filter": filtered}, "body": {"enabled": False},
                                "imu": {"enabled": False}, "odometry": {"loam": {"imu": "off"}}})
    scenario = replace(load_scenario(ROOT / "scenarios" / "scene3.sumocfg"), run_length=60.0)
    metrics = ClosedLoop(scenario, config).run().metrics
    for key, value in BEFORE[(method, filtered)].items():
        assert metrics[key] == (value if isinstance(value, (str, int)) else pytest.approx(value, rel=1e-6)), key
