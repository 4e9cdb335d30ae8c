#!/usr/bin/env python
"""The closeness curve: open-loop drift against the feature side's distance, at the lane
centre and hugging the feature side, for each estimator, on identical sweeps.

For each facade distance a stretch is written (``scenes.stretches``: a straight three-lane
road, one row of buildings with detailed facades on the left at that distance, nothing else);
the ego drives it open loop from rest to 8 m/s in 2 s, then 150 m at the lane centre (Y = 0)
and in the lane next to the facades (Y = +3.5 m), each seed once; every estimator registers
the identical recorded sweeps (the sensors on the sprung body, with the IMU).

    python tools/closeness_curve.py                          # 10 .. 30 m, 2 seeds, loam and loam-lidar
    python tools/closeness_curve.py --distances 18 22 24 25 26 --seeds 3 --estimators loam-lidar
    python tools/closeness_curve.py --quick                  # 2 distances, 1 seed, loam-lidar: a smoke check

Writes OUT/stretches/ (the scenarios), OUT/curve.csv (a row a drive and estimator),
OUT/summary.md (drift % of distance, mean +- std over the seeds, per distance, lane and
estimator, and hugging's gain) and OUT/curve.png (drift against distance, a line per lane and
estimator, log scale, the seeds' spread as bars).
"""

from __future__ import annotations

import argparse
import csv
import os
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent

from ladfn_sumo.errors import check_numbers, fail
from ladfn_sumo.odometry.names import ESTIMATORS

DISTANCES = (10.0, 12.0, 14.0, 16.0, 18.0, 20.0, 21.0, 22.0, 23.0, 24.0, 25.0, 26.0, 28.0, 30.0)  # finer near the cliff
LANES = {"lane centre": 0.0, "hugging": 3.5}  # [m] Y of the drive


def drive(job: tuple) -> list[dict]:
    """One stretch, lane and seed: recorded once, registered by every estimator."""
    from ladfn_sumo.experiments.calibration import record_open_loop, replay
    from ladfn_sumo.odometry.base import OdometryConfig, estimator_settings
    from ladfn_sumo.sensor.body import BodyConfig
    from ladfn_sumo.sensor.imu import ImuConfig
    from ladfn_sumo.world.world import CastingConfig

    cfg, distance, lane, seed, estimators, threads = job
    recording = record_open_loop(Path(cfg), lateral=LANES[lane], seed=seed, casting=CastingConfig(threads=threads),
                                 body=BodyConfig(), imu=ImuConfig())
    rows = []
    for name in estimators:
        run = replay(recording, OdometryConfig(**estimator_settings(name, threads)))
        summary = run.summary()
        rows.append({"distance_m": distance, "lane": lane, "seed": seed, "estimator": name,
                     "drift_pct": round(summary["drift_pct"], 4), "z_pct": round(summary["z_pct"], 4)})
    return rows


def summary_markdown(rows: list[dict]) -> str:
    lines = ["| facades [m] | estimator | lane centre drift % | hugging drift % | hugging's gain |",
             "|---|---|---|---|---|"]
    for distance in sorted({r["distance_m"] for r in rows}):
        for name in dict.fromkeys(r["estimator"] for r in rows):
            cell = {}
            for lane in LANES:
                values = np.array([r["drift_pct"] for r in rows if (r["distance_m"], r["estimator"], r["lane"]) ==
                                   (distance, name, lane)])
                cell[lane] = values
            centre, hug = cell["lane centre"], cell["hugging"]
            if not len(centre) or not len(hug):
                continue
            gain = centre.mean() / max(hug.mean(), 1e-9)
            lines.append(f"| {distance:g} | {name} | {centre.mean():.2f} ± {centre.std():.2f} | "
                         f"{hug.mean():.2f} ± {hug.std():.2f} | {gain:.1f}x |")
    return "\n".join(lines) + "\n"


def figure(path: Path, rows: list[dict]) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 4.5), layout="constrained")
    styles = {"lane centre": "-", "hugging": "--"}
    for k, name in enumerate(dict.fromkeys(r["estimator"] for r in rows)):
        for lane, style in styles.items():
            xs = sorted({r["distance_m"] for r in rows if r["estimator"] == name and r["lane"] == lane})
            values = [[r["drift_pct"] for r in rows if (r["estimator"], r["lane"], r["distance_m"]) == (name, lane, x)]
                      for x in xs]
            mean, std = np.array([np.mean(v) for v in values]), np.array([np.std(v) for v in values])
            ax.errorbar(xs, mean, yerr=std, linestyle=style, marker="o", markersize=3, capsize=2, color=f"C{k}",
                        label=f"{name}, {lane}")
    ax.set_yscale("log")
    ax.set_xlabel("facades' distance from the road centre [m] (hugging: 3.5 m nearer)")
    ax.set_ylabel("final xy drift [% of distance]")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    ax.set_title("open loop, 150 m from rest, one facade row and nothing nearer")
    fig.savefig(path, dpi=130)
    plt.close(fig)


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--distances", nargs="+", type=float, default=list(DISTANCES), metavar="M")
    parser.add_argument("--seeds", type=int, default=2)
    parser.add_argument("--estimators", nargs="+", default=["loam", "loam-lidar"], choices=list(ESTIMATORS))
    parser.add_argument("--jobs", type=int, default=2, help="worker processes (one SUMO each)")
    parser.add_argument("--out", type=Path, default=ROOT / "results" / "closeness")
    parser.add_argument("--quick", action="store_true", help="22 and 26 m, 1 seed, loam-lidar")
    args = parser.parse_args(argv)
    check_numbers(args, distances=(">", 4.0), seeds=(">=", 1), jobs=(">=", 1))
    if args.quick:
        args.distances, args.seeds, args.estimators = [22.0, 26.0], 1, ["loam-lidar"]
    if args.out.exists() and not args.out.is_dir():
        fail(f"--out {args.out}: is a file; give a folder")
    from ladfn_sumo.scenes.road import netconvert
    from ladfn_sumo.scenes.stretches import write_stretch

    tool = netconvert()
    stretches = {d: write_stretch(args.out / "stretches" / f"facades_{d:g}m", d, tool) for d in args.distances}
    share = max(1, (os.cpu_count() or 1) // args.jobs)
    jobs = [(str(cfg), d, lane, seed, args.estimators, share) for d, cfg in stretches.items() for lane in LANES
            for seed in range(args.seeds)]
    start = time.perf_counter()
    with ProcessPoolExecutor(args.jobs) as pool:
        rows = [row for result in pool.map(drive, jobs) for row in result]
    with open(args.out / "curve.csv", "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    print(report(args.out, args.seeds) + f"\n{(time.perf_counter() - start) / 60:.1f} min wall on {args.jobs} workers")


def report(out: Path, seeds: int) -> str:
    """OUT/summary.md and OUT/curve.png from OUT/curve.csv; returns the summary."""
    with open(out / "curve.csv", newline="") as handle:
        rows = [{**r, "distance_m": float(r["distance_m"]), "seed": int(r["seed"]), "drift_pct": float(r["drift_pct"]),
                 "z_pct": float(r["z_pct"])} for r in csv.DictReader(handle)]
    text = f"Open-loop drift against the facades' distance ({seeds} seeds):\n\n" + summary_markdown(rows)
    (out / "summary.md").write_text(text)
    figure(out / "curve.png", rows)
    return text


if __name__ == "__main__":
    main()
