#!/usr/bin/env python
"""The junction benchmark: seeded routes with turns through signalled junctions (a
netgenerate 4x4 grid with lights, and the shipped OpenStreetMap sample), every method,
traffic along the route and across it.

    python tools/junction_benchmark.py                       # 30 routes, oracle and loam, the four methods
    python tools/junction_benchmark.py --routes 6 --odometry oracle --jobs 2
    python tools/junction_benchmark.py --quick               # 3 routes, oracle, Vanilla Stanley and LADFN

Writes OUT/networks/ (the grid and the imported sample), OUT/routes/<route>/ (each route's
scenario), a folder a run (as the sweep's, resumable), OUT/results.csv and OUT/summary.md:
per estimator and method the goals, collisions, departures, timeouts, the red lights met
(within 15 m of a stop line while red), stood at and run, the ticks spent standing inside
a junction, and the largest lateral acceleration in a turn (against the 3 m/s^2 bound).
"""

from __future__ import annotations

import argparse
import csv
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

from ladfn_sumo.errors import LadfnError, fail, interruptible
from ladfn_sumo.experiments import backends, junctions, sweep
from ladfn_sumo.experiments.provenance import source_commit
from ladfn_sumo.loop.route import LATERAL_LIMIT
from ladfn_sumo.odometry.names import ESTIMATORS, JUDGES


def parse(argv=None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--routes", type=int, default=30, help="how many seeded routes")
    parser.add_argument("--seed", type=int, default=0, help="the routes' seed (route k from default_rng([seed, k]))")
    parser.add_argument("--methods", nargs="+", default=list(sweep.METHODS), choices=list(sweep.METHODS))
    parser.add_argument("--odometry", nargs="+", default=["oracle", "loam"], choices=list(ESTIMATORS))
    parser.add_argument("--judges", nargs="+", choices=list(JUDGES), default=None, metavar="NAME",
                        help="estimators that register every run's sweeps beside the driving one and never steer "
                             "(odometry.judges): the summaries give the paired ratios as each judge measured the "
                             f"drift; one or more of {', '.join(JUDGES)}")
    parser.add_argument("--jobs", type=int, default=2, help="worker processes, one SUMO each")
    parser.add_argument("--out", type=Path, default=ROOT / "results" / "junctions")
    parser.add_argument("--config", type=Path, default=None, metavar="FILE",
                        help="a run configuration (YAML, as for python -m ladfn_sumo.run --config) under every "
                             "run: the sweep sets each run's method, filter, seed, LIDAR range and estimator on "
                             "top; the folder keeps it (settings.yaml) and refuses other settings later")
    parser.add_argument("--quick", action="store_true", help="3 routes, oracle, Vanilla Stanley and LADFN")
    args = parser.parse_args(argv)
    if args.quick:
        args.routes, args.odometry, args.methods = 3, ["oracle"], ["Vanilla Stanley", "LADFN"]
    for flag, value, least in (("--routes", args.routes, 1), ("--seed", args.seed, 0), ("--jobs", args.jobs, 1)):
        if value < least:
            fail(f"{flag} {value}: give {least} or more")
    if args.out.exists() and not args.out.is_dir():
        fail(f"--out {args.out}: is a file; give a folder")
    try:
        args.settings = sweep.read_settings(args.config, args.judges)
    except LadfnError as err:
        fail(str(err))
    return args


def main(argv=None) -> None:
    interruptible()
    args = parse(argv)
    try:
        sweep.claim_settings(args.out, args.settings)
    except LadfnError as err:
        fail(str(err))
    args.out.mkdir(parents=True, exist_ok=True)
    nets = junctions.networks(args.out / "networks", ROOT)
    specs = {spec.name: spec for spec in (junctions.draw(args.seed, k, nets) for k in range(args.routes))}
    scenarios = {name: junctions.write(spec, nets, args.out / "routes") for name, spec in specs.items()}
    share, commit = 1, source_commit()
    all_jobs = [sweep.Job(str(cfg), name, label, 45.0, 0, odometry, share, settings=args.settings, commit=commit)
                for name, cfg in scenarios.items() for odometry in args.odometry for label in args.methods]
    try:
        todo = sweep.pending(all_jobs, args.out / "runs")
    except LadfnError as err:
        fail(str(err))
    print(f"{len(specs)} routes, {len(all_jobs)} runs, {len(all_jobs) - len(todo)} already done")
    start = time.perf_counter()
    failed = backends.run_with_progress(todo, args.out / "runs", "junctions", "local", args.jobs)
    rows = junctions.collect(all_jobs, specs, args.out / "runs")
    with open(args.out / "results.csv", "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=junctions.COLUMNS)
        writer.writeheader()
        writer.writerows({k: r.get(k) for k in junctions.COLUMNS} for r in rows)
    turns = "".join(spec.turns for spec in specs.values())
    text = (f"{len(specs)} routes (seed {args.seed}): {sum(s.network == 'grid' for s in specs.values())} on the grid, "
            f"{sum(s.network == 'osm' for s in specs.values())} on the OSM sample; turns: {turns.count('r')} right, "
            f"{turns.count('l')} left, {turns.count('s')} straight on.\n\n"
            + junctions.summary_markdown(rows, LATERAL_LIMIT))
    (args.out / "summary.md").write_text(text)
    print(text + f"\nthis invocation took {(time.perf_counter() - start) / 60:.1f} min")
    backends.exit_on_failures(failed)


if __name__ == "__main__":
    main()
