#!/usr/bin/env python
"""Benchmark the closed loop: for each stage (SUMO, world, the sprung body, the IMU and the
wheel speeds, LIDAR, features and y_c, odometry, the fused graph (loam:
preintegration and iSAM2, out of the odometry's time), the judging estimators, planner, control, the recorder;
"other" is the rest) the median, p90 and mean ms a tick and its share, and the real-time factor,
on scene 3 with the default settings (LADFN, loam with the IMU, 45 m).

    python tools/bench_loop.py [--scenario scenarios/scene3.sumocfg] [--method ladfn] [--seed 0]
    python tools/bench_loop.py --estimators loam loam-lidar   # side by side, one run each, this session
    python tools/bench_loop.py --all          # scenes 1-5, one line each

With loam, also its registration's work a sweep: deskew rounds, pairing rounds and the
wide-kernel retries after a sweep the guess did not foresee.

One whole run a scene; run it with nothing else on the machine. Tails matter for real
time: the p90 column shows them.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from ladfn_sumo.config import load_config
from ladfn_sumo.errors import check_numbers
from ladfn_sumo.loop import ClosedLoop
from ladfn_sumo.odometry.names import ESTIMATORS, JUDGES, estimator_settings
from ladfn_sumo.simulation.scenario import load_scenario

ROOT = Path(__file__).resolve().parent.parent
STAGES = ["sumo", "world", "body", "lidar", "features", "odometry", "graph", "judges", "planner", "control", "record"]


def bench(scenario: Path, method: str, estimator: str, seed: int,
          judges: tuple[str, ...] = ()) -> tuple[dict, float, float, int, dict]:
    odometry = {**estimator_settings(estimator), "judges": list(judges)}
    config = load_config(None, {"run": {"method": method, "seed": seed}, "odometry": odometry})
    loop = ClosedLoop(load_scenario(scenario), config)
    start = time.perf_counter()
    result = loop.run()
    wall = time.perf_counter() - start
    ticks = dict(result.stage_ticks)
    ticks["other"] = np.maximum(ticks["tick"] - sum(ticks.get(s, 0.0) for s in STAGES), 0.0)
    return ticks, result.metrics["duration_s"], wall, result.metrics["ticks"], result.work


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--scenario", type=Path, default=ROOT / "scenarios" / "scene3.sumocfg")
    parser.add_argument("--all", action="store_true", help="scenes 1-5, the real-time factor of each")
    parser.add_argument("--method", choices=["stanley", "ladfn"], default="ladfn")
    parser.add_argument("--estimators", nargs="+", choices=[e for e in ESTIMATORS if e != "oracle"],
                        default=["loam"], help="each one whole run, side by side (default: loam, the loop's)")
    parser.add_argument("--judges", nargs="+", choices=list(JUDGES), default=[], metavar="NAME",
                        help="each estimator also run with these judging estimators, side by side: their cost")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    check_numbers(args, seed=(">=", 0))
    if args.all:
        print("| scene | estimator | ticks | ms a tick: median / p90 / mean | real-time factor |\n"
              "|---|---|---|---|---|")
        for scenario in sorted((ROOT / "scenarios").glob("scene*.sumocfg")):
            for estimator in args.estimators:
                ticks, simulated, wall, n, _ = bench(scenario, args.method, estimator, args.seed)
                ms = 1000 * ticks["tick"]
                print(f"| {scenario.stem} | {estimator} | {n} | {np.median(ms):.1f} / {np.percentile(ms, 90):.1f} / "
                      f"{ms.mean():.1f} | {simulated / wall:.2f}x |")
        return
    runs = {name: bench(args.scenario, args.method, name, args.seed) for name in args.estimators}
    if args.judges:  # the same runs with the judges beside: the drive is the same, the cost is theirs
        runs.update({f"{name} judged by {' and '.join(args.judges)}": bench(args.scenario, args.method, name,
                                                                            args.seed, tuple(args.judges))
                     for name in args.estimators})
    for name, (_, simulated, wall, n, counts) in runs.items():
        work = ", ".join(f"{v / n:.2f} {k}" for k, v in counts.items())
        print(f"{args.scenario.name}, {args.method}, {name}: {n} ticks, {simulated:.1f} s simulated, "
              f"{wall:.1f} s wall, real-time factor {simulated / wall:.2f}x" + (f"; a sweep: {work}" if work else ""))
    print("\n| stage | " + " | ".join(f"{name}: median / p90 / mean ms, share" for name in runs) + " |")
    print("|---|" + "---|" * len(runs))
    shown = [s for s in STAGES if s != "graph" or any("graph" in ticks for ticks, *_ in runs.values())]  # the graph
    for stage in shown + ["other", "tick"]:
        cells = []
        for ticks, _, _, n, _ in runs.values():
            ms = 1000 * ticks.get(stage, np.zeros(n))
            cells.append(f"{np.median(ms):.1f} / {np.percentile(ms, 90):.1f} / {ms.mean():.1f}, "
                         f"{100 * ms.sum() / 1000 / ticks['tick'].sum():.0f} %")
        print(f"| {'a tick' if stage == 'tick' else stage} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
