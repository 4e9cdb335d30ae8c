"""The closed-loop planner benchmark: the situation family keeps its stated rules, its
files are ordinary SUMO scenarios, SUMO changes the lanes of the lane changers, and the
shipped planner drives a few situations to the goal with the oracle odometry."""

from __future__ import annotations

import math

import numpy as np
import pytest
import sumolib

from ladfn_sumo.experiments import benchmark
from ladfn_sumo.scenes import situations
from ladfn_sumo.scenes.authoring import LENGTHS
from ladfn_sumo.scenes.road import netconvert
from ladfn_sumo.simulation.scenario import load_scenario


def test_the_family_keeps_its_rules_and_is_fixed_by_its_seed():
    family = [situations.draw(0, k) for k in range(300)]
    assert family == [situations.draw(0, k) for k in range(300)]
    assert family != [situations.draw(1, k) for k in range(300)]
    for s in family:
        assert 2 <= s.lanes <= 4 and 60.0 <= s.run_length <= 100.0 and 1 <= len(s.traffic) <= 3
        assert 0 <= s.ego_lane < s.lanes and abs(s.curve_deg) <= 60.0
        lanes = [s.ego_lane + t.lane for t in s.traffic]
        assert all(0 <= lane < s.lanes for lane in lanes)
        assert all(-25.0 <= t.gap <= 35.0 and 4.0 <= t.speed <= 11.0 for t in s.traffic)
        placed = [(s.ego_lane, 0.0)] + [(lane, t.gap) for lane, t in zip(lanes, s.traffic)]
        for i, (la, ga) in enumerate(placed):  # nobody starts on top of anybody
            assert all(la != lb or abs(ga - gb) >= 9.0 for lb, gb in placed[i + 1:])
    vehicles = [t for s in family for t in s.traffic]
    changers = [t for t in vehicles if t.keep_right]
    assert 0.15 < len(changers) / len(vehicles) < 0.4
    assert {"car", "van"} == {t.type for t in vehicles} and {s.buildings for s in family} == set(situations.SIDES)
    curved = [s for s in family if s.curve_deg]
    assert 0.35 < len(curved) / len(family) < 0.65
    assert min(s.curve_deg for s in curved) < 0 < max(s.curve_deg for s in curved)
    assert any(t.speed < 8.0 for t in vehicles) and any(t.speed > 8.0 for t in vehicles)
    assert any(t.gap < -LENGTHS[t.type] for t in vehicles) and any(t.gap > 5.0 for t in vehicles)


def test_a_situation_is_an_ordinary_scenario_with_its_road(tmp_path):
    situation = next(s for s in (situations.draw(0, k) for k in range(50)) if abs(s.curve_deg) > 30.0)
    cfg = situations.write(situation, tmp_path / situation.name, netconvert())
    scenario = load_scenario(cfg)
    assert scenario.run_length == pytest.approx(situation.run_length) and scenario.cruise_speed == 8.0
    edge = sumolib.net.readNet(str(scenario.net_file)).getEdge("road")
    assert edge.getLaneNumber() == situation.lanes
    shape = np.array(edge.getShape())
    turned = math.degrees(math.atan2(*(shape[-1] - shape[-2])[::-1]) - math.atan2(*(shape[1] - shape[0])[::-1]))
    assert turned == pytest.approx(situation.curve_deg, abs=3.0)


def test_sumo_moves_a_lane_changer_across_lanes(tmp_path):
    from ladfn_sumo.config import load_config
    from ladfn_sumo.loop import ClosedLoop

    situation = situations.draw(0, 62)  # straight, 3 lanes: a car in the ego's (left) lane ahead, changing lanes
    assert abs(situation.curve_deg) < 1.0 and situation.traffic[0].keep_right and situation.traffic[0].lane == 0
    cfg = situations.write(situation, tmp_path / situation.name, netconvert())
    job = benchmark.BenchJob(str(cfg), situation.name, "Vanilla Stanley")
    result = ClosedLoop(load_scenario(cfg), load_config(None, job.overrides())).run()
    (track,) = result.traffic.values()
    lateral = np.array(track)[:, 1]  # the road runs along x
    assert lateral.max() - lateral.min() > 3.0  # at least one lane


def test_the_shipped_planner_drives_situations_of_the_family_to_the_goal(tmp_path):
    picked = [situations.draw(0, k) for k in (3, 5)]  # a curve with two vehicles; a curve with three
    jobs = []
    for situation in picked:
        cfg = situations.write(situation, tmp_path / "situations" / situation.name, netconvert())
        jobs.append(benchmark.BenchJob(str(cfg), situation.name, "PPO"))
    for job in jobs:
        _, metrics, error = benchmark.run_bench_job(job, tmp_path)
        assert error is None and metrics["end_reason"] == "goal", (job.situation, metrics and metrics["end_reason"])
        assert metrics["min_gap_m"] > 0.0 and metrics["odometry"] == "oracle"
        assert benchmark.done(job, tmp_path) and "--odometry oracle" in job.command()
    rows, failures = benchmark.summarise(jobs, tmp_path)
    (row,) = rows
    assert row.runs == row.goals == 2 and row.collisions == row.departures == 0 and not failures
    assert 2.0 < row.mean_speed < 11.0 and row.median_time_to_goal > 0.0
