"""The closed-loop planner benchmark: planners driven through a seeded family of traffic
situations (``situations``) with the ``oracle`` odometry, so what is measured is the
planner and the car, not the estimator.

Each run is the ordinary closed loop (``ClosedLoop``) with the situation's scenario;
its ``metrics.json`` lands in ``OUT/<situation>/<policy>/`` (staged, so a run that
stops leaves nothing half-written) and a second invocation skips the finished ones.
"""

from __future__ import annotations

import json
import statistics
import traceback
from dataclasses import dataclass
from pathlib import Path

from ladfn_sumo.errors import caused_by_interrupt

POLICIES = {  # label -> (method, planner.policy); "PPO" is the model given (the shipped one by default)
    "PPO": ("ladfn", "ppo"),
    "greedy": ("ladfn", "greedy"),
    "keep-lane": ("ladfn", "keep-lane"),
    "Vanilla Stanley": ("stanley", "ppo"),
}
FOLDERS = {"PPO": "ppo", "greedy": "greedy", "keep-lane": "keep_lane", "Vanilla Stanley": "stanley"}


@dataclass(frozen=True)
class BenchJob:
    scenario: str  # the situation's .sumocfg
    situation: str
    label: str  # one of POLICIES
    model: str | None = None  # the PPO model (None: the shipped one)
    seed: int = 0  # the run's (SUMO, LIDAR)
    smoothing: float | None = None  # planner.smoothing (None: its default)

    @property
    def folder(self) -> str:
        return f"{self.situation}/{FOLDERS[self.label]}"

    def overrides(self) -> dict:
        method, policy = POLICIES[self.label]
        planner = {"policy": policy, **({"model": self.model} if self.model else {}),
                   **({"smoothing": self.smoothing} if self.smoothing is not None else {})}
        return {"run": {"method": method, "seed": self.seed}, "odometry": {"backend": "oracle"}, "planner": planner}

    def command(self) -> str:
        """The CLI line that reruns this run (with its plots)."""
        method, policy = POLICIES[self.label]
        extra = f" --policy {policy}" if method == "ladfn" and policy != "ppo" else ""
        settings = {**({"model": self.model} if self.model and self.label == "PPO" else {}),
                    **({"smoothing": self.smoothing} if self.smoothing is not None and method == "ladfn" else {})}
        model = f" --config FILE.yaml (planner: {settings})" if settings else ""
        return (f"python -m ladfn_sumo.run {self.scenario} --method {method}{extra} --odometry oracle "
                f"--seed {self.seed}{model}")


def run_bench_job(job: BenchJob, out: Path) -> tuple[BenchJob, dict | None, str | None]:
    """A worker's entry: (job, metrics, None) or (job, None, the error's last lines)."""
    from ladfn_sumo.config import dump_config, load_config
    from ladfn_sumo.experiments.report import write_files
    from ladfn_sumo.loop import ClosedLoop
    from ladfn_sumo.simulation.scenario import load_scenario

    try:
        config = load_config(None, job.overrides())
        result = ClosedLoop(load_scenario(job.scenario), config).run()
        metrics = json.dumps(result.metrics, indent=2, sort_keys=True) + "\n"
        write_files(out / job.folder, {"config.yaml": dump_config(config).encode(), "metrics.json": metrics.encode()})
        return job, result.metrics, None
    except Exception as err:
        if caused_by_interrupt(err):
            raise KeyboardInterrupt from err
        return job, None, traceback.format_exc(limit=3)


def done(job: BenchJob, out: Path) -> bool:
    return (out / job.folder / "metrics.json").is_file()


def metrics_of(job: BenchJob, out: Path) -> dict:
    return json.loads((out / job.folder / "metrics.json").read_text())


@dataclass(frozen=True)
class Row:
    label: str
    runs: int
    collisions: int
    departures: int
    goals: int
    mean_speed: float  # [m/s] distance / time, over the runs
    min_gap: float  # [m] the smallest box-to-box gap of any run (no vehicle seen: not counted)
    median_min_gap: float  # [m] the median over runs of each run's smallest gap
    median_time_to_goal: float  # [s] over the runs that reached the goal
    yaw_rate_rms: float  # [deg/s] the true car's, the mean over runs of each run's RMS
    yaw_rate_max: float  # [deg/s] the largest of any run


def summarise(jobs: list[BenchJob], out: Path) -> tuple[list[Row], list[tuple[BenchJob, str]]]:
    """A row a policy, and the failures (collision, departure, no goal) with their reason."""
    rows, failures = [], []
    for label in POLICIES:
        mine = [j for j in jobs if j.label == label and done(j, out)]
        if not mine:
            continue
        metrics = [metrics_of(j, out) for j in mine]
        gaps = [m["min_gap_m"] for m in metrics if m.get("min_gap_m") is not None]
        goals = [m["duration_s"] for m in metrics if m["end_reason"] == "goal"]
        for job, m in zip(mine, metrics):
            if m["end_reason"] != "goal":
                hit = f" with {m['collided_with']}" if m.get("collided_with") else ""
                failures.append((job, f"{m['end_reason']}{hit} after {m['distance_m']:.0f} m"))
        rows.append(Row(label, len(mine), sum(m["end_reason"].startswith("collision") for m in metrics),
                        sum(m["end_reason"] == "road departure" for m in metrics), len(goals),
                        statistics.fmean(m["distance_m"] / max(m["duration_s"], 1e-9) for m in metrics),
                        min(gaps) if gaps else float("nan"), statistics.median(gaps) if gaps else float("nan"),
                        statistics.median(goals) if goals else float("nan"),
                        statistics.fmean(m["yaw_rate_rms_deg_s"] for m in metrics),
                        max(m["yaw_rate_max_deg_s"] for m in metrics)))
    return rows, failures


def table(rows: list[Row]) -> str:
    lines = ["| policy | runs | collisions | road departures | goal | mean speed m/s | min gap m (smallest / median) "
             "| time to goal s (median) | yaw rate deg/s (RMS / max) |", "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r.label} | {r.runs} | {r.collisions} | {r.departures} | {r.goals} | {r.mean_speed:.2f} | "
                     f"{r.min_gap:.2f} / {r.median_min_gap:.2f} | {r.median_time_to_goal:.1f} | "
                     f"{r.yaw_rate_rms:.1f} / {r.yaw_rate_max:.1f} |")
    return "\n".join(lines) + "\n"
