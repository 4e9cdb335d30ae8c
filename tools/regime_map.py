#!/usr/bin/env python
"""The regime map: where active navigation pays. For each cell of a grid — the feature side's
facade band x the traffic (none; vans beside the ego, in the lane away from the features;
a van between the ego and the features) — a family of scenes is drawn from the written rules
(``scenes.rules``) with that one parameter moved, and the four methods drive each (the
unfiltered pair only where there is no traffic), 45 m, seed 0, with each estimator.

    python tools/regime_map.py                  # 4 bands x 3 traffic x loam, loam-lidar, 8 scenes a cell
    python tools/regime_map.py --scenes 12 --bands 18-20 22-24 --traffic none between
    python tools/regime_map.py --quick          # two cells, one scene each, loam-lidar: a minute-scale check
    python tools/regime_map.py --worlds lone --traffic none --bands 18-20 22-24 26-28   # the curve's world
    python tools/regime_map.py --backend ray --address HEAD:6379   # as Ray tasks (pip install ray)

The default grid is 640 runs of 100-150 m, about an hour with --jobs 2 on two cores
(tools/reference/README.md has the last wall time; docs/regime.md its reading). The runs are
the sweep's (``experiments.sweep``: a folder a run, finished runs skipped, so an interrupted
map resumes; Ctrl-C stops it cleanly), the scenes written once into OUT/scenes/ and kept.

Writes OUT/results.csv (a row a run, the sweep's columns), OUT/cells.csv (a row per cell,
estimator and pair), OUT/summary.md (the cells' table with the paired ratios' bootstrap 95 %
intervals) and OUT/heatmap.png (the average-drift ratio per cell, the interval in it, a frame
where the interval lies above 1).
"""

from __future__ import annotations

import argparse
import csv
import os
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

from ladfn_sumo.errors import LadfnError, check_numbers, fail, interrupted, interruptible
from ladfn_sumo.experiments import backends, regime, sweep
from ladfn_sumo.odometry.names import ESTIMATORS, JUDGES

CELL_COLUMNS = ("world", "band", "traffic", "estimator", "pair", "scenes", "stanley_final_pct", "ratio_avg",
                "low_avg", "high_avg", "ratio_final", "low_final", "high_final", "pairs", "departures_stanley",
                "departures_ladfn", "collisions_stanley", "collisions_ladfn")


def span(text: str) -> tuple[float, float]:
    try:
        low, high = (float(v) for v in text.split("-"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: give LOW-HIGH in metres, e.g. 18-20") from None
    if not 0.0 < low <= high:
        raise argparse.ArgumentTypeError(f"{text!r}: give 0 < LOW <= HIGH, e.g. 18-20")
    return low, high


def parse(argv=None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--scenes", type=int, default=8, help="scenes a cell (scene k is the same road in every cell)")
    parser.add_argument("--seed", type=int, default=0, help="the family seed the cells' scenes are drawn by")
    parser.add_argument("--bands", nargs="+", type=span, default=list(regime.BANDS),
                        help="the rich blocks' facade distance from the road centre, LOW-HIGH [m] (default: "
                             + " ".join(f"{a:g}-{b:g}" for a, b in regime.BANDS) + ")")
    parser.add_argument("--run", type=span, default=None,
                        help=f"the runs' length LOW-HIGH [m] (default {regime.RUN[0]:g}-{regime.RUN[1]:g}, "
                             "--quick 60-60)")
    parser.add_argument("--traffic", nargs="+", choices=list(regime.TRAFFIC), default=list(regime.TRAFFIC))
    parser.add_argument("--worlds", nargs="+", choices=list(regime.WORLDS), default=["rules"],
                        help="rules: the family's alternating rich and poor blocks (default); lone: one facade row "
                             "along the whole run and nothing else, the closeness curve's world")
    parser.add_argument("--estimators", nargs="+", choices=list(ESTIMATORS), default=["loam", "loam-lidar"],
                        help="with the car's IMU (loam) and LIDAR-only (loam-lidar) by default")
    parser.add_argument("--judges", nargs="+", choices=list(JUDGES), default=None, metavar="NAME",
                        help="estimators that register every run's sweeps beside the driving one and never steer "
                             "(odometry.judges): the summaries give the paired ratios as each judge measured the "
                             f"drift; one or more of {', '.join(JUDGES)}")
    parser.add_argument("--jobs", type=int, default=None,
                        help="local: worker processes, one SUMO each (default 2); ray: runs in flight at once "
                             "(default 0: as many as the cluster's CPUs take)")
    parser.add_argument("--backend", choices=["local", "ray"], default="local")
    parser.add_argument("--address", default=None, help="ray: the cluster to join (default: $RAY_ADDRESS, else local)")
    parser.add_argument("--out", type=Path, default=ROOT / "results" / "regime")
    parser.add_argument("--config", type=Path, default=None, metavar="FILE",
                        help="a run configuration (YAML, as for python -m ladfn_sumo.run --config) under every "
                             "run: the sweep sets each run's method, filter, seed, LIDAR range and estimator on "
                             "top; the folder keeps it (settings.yaml) and refuses other settings later")
    parser.add_argument("--reuse", type=Path, default=None, metavar="BASE",
                        help="another map's --out: each run it holds with identical inputs (the same scene files, "
                             "the same configuration as far as the run reads it — a Vanilla Stanley run reads none "
                             "of LADFN's planner keys — and the same clean commit) is copied, not run again")
    parser.add_argument("--quick", action="store_true",
                        help="one band (22-24 m), no traffic and a van between, one scene of 60 m (or --run), "
                             "loam-lidar")
    args = parser.parse_args(argv)
    check_numbers(args, scenes=(">=", 1), seed=(">=", 0))
    if args.quick:
        args.bands, args.traffic, args.scenes, args.estimators = [(22.0, 24.0)], ["none", "between"], 1, ["loam-lidar"]
    if args.run is None:
        args.run = (60.0, 60.0) if args.quick else regime.RUN
    if args.jobs is None:
        args.jobs = 2 if args.backend == "local" else 0
    if args.jobs < (1 if args.backend == "local" else 0):
        fail(f"--jobs {args.jobs}: give at least 1 worker (ray: 0 or more)")
    if args.address and args.backend != "ray":
        fail("--address is for --backend ray; add --backend ray or drop --address")
    if args.reuse is not None and not (args.reuse / "runs").is_dir():
        fail(f"--reuse {args.reuse}: holds no map's runs (no runs/ folder); give a map's --out")
    try:
        args.settings = sweep.read_settings(args.config, args.judges)
    except LadfnError as err:
        fail(str(err))
    return args


def report(out: Path, cells: list, estimators, seed: int, scenes: int, run: tuple[float, float]) -> list[dict]:
    """The map's cells.csv, summary.md and heatmap.png from its results.csv; returns its rows."""
    rows = sweep.read_csv(out / "results.csv")
    judged = {e: sweep.judges([r for r in rows if r["odometry"] == e]) for e in estimators}
    table = [c for cell in cells for estimator in estimators for judge in ["", *judged[estimator]]
             for c in regime.summarise(cell, rows, estimator, judge)]
    with open(out / "cells.csv", "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=CELL_COLUMNS)
        writer.writeheader()
        writer.writerows(table)
    (out / "summary.md").write_text(
        f"Regime map: family seed {seed}, {scenes} scenes a cell, runs of "
        f"{run[0]:g}-{run[1]:g} m, LIDAR 45 m, seed 0. Ratios Stanley / LADFN on identical input "
        "(> 1: LADFN drifts less), geometric mean over the cell's scenes with a 95 % bootstrap interval "
        "(resampling scenes) over the pairs in which both runs reached the goal (a run cut short drifted over a "
        "shorter road), each method's departures and collisions beside; bold: the interval lies above 1.\n\n"
        + regime.markdown(table))
    regime.heatmap(out / "heatmap.png", table)
    return rows


def main(argv=None) -> None:
    from ladfn_sumo.scenes.road import netconvert

    interruptible()
    args = parse(argv)
    share = max(1, (os.cpu_count() or 1) // args.jobs) if args.backend == "local" else 1
    cells = regime.cells(args.bands, args.traffic, args.run, args.worlds)
    all_jobs = []
    try:
        regime.claim(args.out, args.seed, args.run)
        sweep.claim_settings(args.out, args.settings)
        tool = netconvert()
        for cell in cells:
            scenes = regime.write_cell(cell, args.seed, args.scenes, args.out / "scenes" / cell.name, tool)
            all_jobs += regime.jobs(cell, scenes, args.estimators, share, args.settings)
        sweep.check_jobs(all_jobs)
        todo = sweep.pending(all_jobs, args.out / "runs")
    except LadfnError as err:
        fail(str(err))
    except KeyboardInterrupt:
        interrupted("while writing the scenes; the finished ones are kept, run the same command again to resume")
    print(f"{len(cells)} cells x {len(args.estimators)} estimators, {args.scenes} scenes a cell: {len(all_jobs)} runs, "
          f"{len(all_jobs) - len(todo)} already done", end="")
    if args.reuse is not None:
        left = sweep.reuse(todo, args.out / "runs", args.reuse / "runs")
        print(f", {len(todo) - len(left)} with identical inputs copied from {args.reuse}", end="")
        todo = left
    print(f", {len(todo)} to run")
    start = time.perf_counter()
    failed = backends.run_with_progress(todo, args.out / "runs", "map", args.backend, args.jobs, args.address)
    wall = time.perf_counter() - start
    rows = sweep.collect(all_jobs, args.out / "runs")
    sweep.write_csv(rows, args.out / "results.csv")
    rows = report(args.out, cells, args.estimators, args.seed, args.scenes, args.run)
    print(f"{len(rows)} runs in {args.out / 'results.csv'}; this invocation took {wall / 60:.1f} min")
    print((args.out / "summary.md").read_text())
    backends.exit_on_failures(failed)


if __name__ == "__main__":
    main()
