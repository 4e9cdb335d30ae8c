#!/usr/bin/env python
"""Odometry calibration: drift as % of distance per backend on purpose-built stretches.

The ego drives open loop (no estimate feeds back) from rest to 8 m/s in 2 s, then at
constant speed, along a fixed lateral line for 150 m of ``scenarios/calibration``:

  (a) rich:    buildings with detailed facades on the left, 18-20 m from the road centre
               (a wide street: parking and sidewalk before them), lamps at 7.6 m; lane
               centre (Y = 0)
  (b) hug:     the same stretch, hugging the feature side (left lane, Y = +3.5 m)
  (c) poor:    ground and sparse trees only, lane centre
  (d) traffic: the rich stretch with two vans within 10 m (left lane just ahead, own
               lane ahead), starting and driving with the ego, unfiltered
  (e) traffic + F: the same, vehicle points filtered out ("+F")
  (d', e')     the same two vans on the poor stretch, unfiltered and filtered
  (a*, b*)     as (a, b) with the facades 8 m closer (10-12 m from the road centre)

Drift % = final xy translation error / distance travelled x 100, mean +- std over seeds.

    python tools/calibrate_odometry.py [--seeds 3] [--jobs 2] [--backends loam kiss]
    python tools/calibrate_odometry.py --backends loam --set motion_window=1 --seeds 1   # last-sweep guess
    python tools/calibrate_odometry.py --backends loam --ramp 0 --seeds 1                 # start at speed
"""

from __future__ import annotations

import argparse
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parent.parent
STRETCHES = {
    "(a) rich, lane centre": ("rich", 0.0, False),
    "(b) rich, hugging the feature side": ("rich", 3.5, False),
    "(c) poor: ground, sparse trees": ("poor", 0.0, False),
    "(d) rich + two vans within 10 m, unfiltered": ("traffic_rich", 0.0, False),
    "(e) rich + two vans within 10 m, filtered (+F)": ("traffic_rich", 0.0, True),
    "(d') poor + two vans within 10 m, unfiltered": ("traffic_poor", 0.0, False),
    "(e') poor + two vans within 10 m, filtered (+F)": ("traffic_poor", 0.0, True),
    "(a*) rich, facades 8 m closer, lane centre": ("rich_near", 0.0, False),
    "(b*) the same, hugging the feature side": ("rich_near", 3.5, False),
}


def one_run(job: tuple[str, str, int, dict, float]) -> tuple[str, str, int, float, float]:
    from ladfn_sumo.evaluation.calibration import drive_open_loop
    from ladfn_sumo.evaluation.metrics import drift_metrics
    from ladfn_sumo.odometry.base import OdometryConfig

    backend, stretch, seed, settings, ramp = job
    scene, lateral, filtered = STRETCHES[stretch]
    config = OdometryConfig(backend=backend, **({backend: settings} if settings else {}))
    run = drive_open_loop(ROOT / "scenarios" / "calibration" / f"{scene}.sumocfg", config,
                          lateral=lateral, filter_vehicles=filtered, seed=seed, ramp=ramp)
    metrics = drift_metrics(run.gt, run.est)
    percent = min(100.0 * metrics.final_drift_m / metrics.distance_m, 999.0)
    return backend, stretch, seed, percent, 1000.0 * run.seconds_per_sweep


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--jobs", type=int, default=2, help="worker processes (one SUMO each)")
    parser.add_argument("--backends", nargs="+", default=["loam", "kiss"], choices=["loam", "kiss"])
    parser.add_argument("--set", nargs="*", default=[], metavar="KEY=VALUE",
                        help="backend settings to change, e.g. motion_window=1 (the loam backend's guess from the last sweep only)")
    parser.add_argument("--ramp", type=float, default=2.0, help="[s] from rest to speed; 0: at speed from the start")
    parser.add_argument("--stretches", nargs="+", default=list(STRETCHES), choices=list(STRETCHES), metavar="NAME")
    args = parser.parse_args()
    settings = {key: yaml.safe_load(value) for key, value in (item.split("=", 1) for item in args.set)}
    jobs = [(b, s, seed, settings, args.ramp) for b in args.backends for s in args.stretches for seed in range(args.seeds)]
    start = time.perf_counter()
    with ProcessPoolExecutor(args.jobs) as pool:
        results = list(pool.map(one_run, jobs))
    print(f"drift [% of distance], mean +- std over {args.seeds} seeds; registration ms/sweep "
          f"({args.jobs} jobs on this machine, {time.perf_counter() - start:.0f} s wall)\n")
    print(f"| stretch | " + " | ".join(f"{b} drift % | {b} ms" for b in args.backends) + " |")
    print("|---|" + "---|---|" * len(args.backends))
    for stretch in args.stretches:
        cells = []
        for backend in args.backends:
            rows = [r for r in results if r[0] == backend and r[1] == stretch]
            drift = np.array([r[3] for r in rows])
            cells += [f"{drift.mean():.2f} +- {drift.std():.2f}", f"{np.mean([r[4] for r in rows]):.0f}"]
        print(f"| {stretch} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
