#!/usr/bin/env python
"""Benchmark the closed loop: ms per tick for each stage (SUMO, world, LIDAR, features,
odometry, planner, control, bookkeeping) and the real-time factor, on scene 3 with the
default settings (LADFN, loam odometry, 45 m LIDAR).

    python tools/bench_loop.py [--scenario scenarios/scene3.sumocfg] [--method ladfn] [--seed 0]

One whole run; the machine is noisy, so read the shares, not the absolute ms.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from ladfn_sumo.config import load_config
from ladfn_sumo.loop import ClosedLoop
from ladfn_sumo.simulation.scenario import load_scenario

ROOT = Path(__file__).resolve().parent.parent


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--scenario", type=Path, default=ROOT / "scenarios" / "scene3.sumocfg")
    parser.add_argument("--method", choices=["stanley", "ladfn"], default="ladfn")
    parser.add_argument("--odometry", choices=["loam", "kiss"], default="loam")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    config = load_config(None, {"run": {"method": args.method, "seed": args.seed}, "odometry": {"backend": args.odometry}})
    loop = ClosedLoop(load_scenario(args.scenario), config)
    start = time.perf_counter()
    result = loop.run()
    wall = time.perf_counter() - start
    ticks = result.metrics["ticks"]
    simulated = result.metrics["duration_s"]
    print(f"{args.scenario.name}, {args.method}, {args.odometry}: {ticks} ticks, {simulated:.1f} s simulated, "
          f"{wall:.1f} s wall, real-time factor {simulated / wall:.2f}x\n")
    print(f"| stage | ms per tick | share |\n|---|---|---|")
    stages = ["sumo", "world", "lidar", "features", "odometry", "planner", "control", "record"]
    accounted = sum(result.timing.get(s, 0.0) for s in stages)
    for stage in stages + ["other"]:
        seconds = result.timing.get(stage, 0.0) if stage != "other" else max(0.0, wall - accounted)
        print(f"| {stage} | {1000 * seconds / ticks:.1f} | {100 * seconds / wall:.0f} % |")
    print(f"| total | {1000 * wall / ticks:.1f} | 100 % |")


if __name__ == "__main__":
    main()
