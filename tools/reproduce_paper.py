#!/usr/bin/env python
"""Reproduce the paper's comparison (Fig. 5): every scene x {Vanilla Stanley, Vanilla
Stanley + F, LADFN, LADFN + F} x LIDAR ranges {45, 50, 55} m x seeds.

    python tools/reproduce_paper.py                 # the full default sweep -> results/paper/
    python tools/reproduce_paper.py --quick         # scene 3 (or --scenes), Stanley + F and LADFN + F, 45 m, 1 seed
    python tools/reproduce_paper.py --jobs 2 --seeds 3 --odometry loam kiss   # the estimators to compare
    python tools/reproduce_paper.py --scenes scenarios/family0 --out results/family0   # a generated family
    python tools/reproduce_paper.py --quick --record recordings/quick   # and every run's sweeps, IMU, truth
    python tools/reproduce_paper.py --backend ray   # the same runs as Ray tasks (pip install ray)
    python tools/reproduce_paper.py --backend ray --address HEAD:6379   # on a cluster (or set RAY_ADDRESS)

Each run writes its own folder under OUT; finished runs are skipped, so an interrupted
sweep resumes where it stopped. With Ray, the code and the shipped model travel to the
workers as the runtime_env's working directory and each scenario's files with its task;
a task returns its run's metrics and files and the driver writes them, so OUT, resume
and results.csv live on the driver's disk only. The nodes need the project's
dependencies installed.

Writes OUT/results.csv (a row a run), OUT/summary.md (the estimators side by side, then for
each: mean +- std over seeds, LADFN/Stanley ratios, paired ratios with bootstrap intervals) and
OUT/comparison.png/.pdf (the first estimator; comparison_<estimator>.png for the others, and
comparison_<judge>_judging_<estimator>.png for each judge, --judges).
"""

from __future__ import annotations

import argparse
import os
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

from ladfn_sumo.errors import LadfnError, check_numbers, fail, interruptible
from ladfn_sumo.experiments import backends, sweep
from ladfn_sumo.odometry.names import ESTIMATORS, JUDGES


def parse(argv=None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--scenes", nargs="+", type=Path, default=None,
                        help=".sumocfg files or folders of them (e.g. a generated family); "
                             "default: scenarios/scene1..5")
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--ranges", nargs="+", type=float, default=list(sweep.RANGES))
    parser.add_argument("--methods", nargs="+", default=list(sweep.METHODS), choices=list(sweep.METHODS))
    parser.add_argument("--odometry", nargs="+", default=["loam", "loam-lidar"], choices=list(ESTIMATORS),
                        help="the estimators, each on the same scenes and seeds: loam (with the car's IMU), "
                        "loam-lidar (the paper's, LIDAR-only), kiss (default: loam loam-lidar)")
    parser.add_argument("--judges", nargs="+", choices=list(JUDGES), default=None, metavar="NAME",
                        help="estimators that register every run's sweeps beside the driving one and never steer "
                             "(odometry.judges): the summaries give the paired ratios as each judge measured the "
                             f"drift; one or more of {', '.join(JUDGES)}")
    parser.add_argument("--jobs", type=int, default=None,
                        help="local: worker processes, one SUMO each (default 2); ray: runs in flight at once, "
                             "one CPU each (default 0: as many as the cluster's CPUs take)")
    parser.add_argument("--backend", choices=["local", "ray"], default="local")
    parser.add_argument("--address", default=None,
                        help="ray: the cluster to join, e.g. 10.0.0.5:6379 (default: $RAY_ADDRESS, else a Ray "
                             "started on this machine)")
    parser.add_argument("--out", type=Path, default=ROOT / "results" / "paper")
    parser.add_argument("--quick", action="store_true", help="a small subset, for a smoke check")
    parser.add_argument("--config", type=Path, default=None, metavar="FILE",
                        help="a run configuration (YAML, as for python -m ladfn_sumo.run --config) under every "
                             "run: the sweep sets each run's method, filter, seed, LIDAR range and estimator on "
                             "top; the folder keeps it (settings.yaml) and refuses other settings later")
    parser.add_argument("--reuse", type=Path, default=None, metavar="BASE",
                        help="another sweep's --out: each run it holds with identical inputs (the same scene files, "
                             "the same configuration as far as the run reads it — a Vanilla Stanley run reads none "
                             "of LADFN's planner keys — and the same clean commit) is copied, not run again")
    parser.add_argument("--record", type=Path, default=None, metavar="DIR",
                        help="also record every run's sweeps, IMU and truth (docs/recordings.md) into "
                             "DIR/<run folder>; about 0.9 GB a simulated minute, the estimate is printed first "
                             "(local backend only)")
    args = parser.parse_args(argv)
    check_numbers(args, seeds=(">=", 1), ranges=(">", 0))
    if args.quick:
        args.scenes = args.scenes or [ROOT / "scenarios" / "scene3.sumocfg"]
        args.methods, args.ranges, args.seeds = ["Vanilla Stanley + F", "LADFN + F"], [45.0], 1  # both estimators
    args.scenes = scene_files(args.scenes) if args.scenes else sorted((ROOT / "scenarios").glob("scene*.sumocfg"))
    if args.jobs is None:
        args.jobs = 2 if args.backend == "local" else 0
    if args.jobs < (1 if args.backend == "local" else 0):
        fail(f"--jobs {args.jobs}: give at least 1 worker (ray: 0 or more)")
    if args.address and args.backend != "ray":
        fail("--address is for --backend ray; add --backend ray or drop --address")
    if args.reuse is not None and not args.reuse.is_dir():
        fail(f"--reuse {args.reuse}: no such folder; give a sweep's --out")
    if args.record is not None:
        if args.backend != "local":
            fail("--record: the recordings are written where the runs run; use it with --backend local")
        from ladfn_sumo.recording import check_record_root

        try:
            check_record_root(args.record)  # the runs' recordings go under it; earlier ones may be there
        except LadfnError as err:
            fail(str(err))
    try:
        args.settings = sweep.read_settings(args.config, args.judges)
    except LadfnError as err:
        fail(str(err))
    return args


def scene_files(paths: list[Path]) -> list[Path]:
    """The .sumocfg files named, a folder standing for every .sumocfg under it."""
    files = []
    for path in paths:
        if path.is_dir():
            found = sorted(path.rglob("*.sumocfg"))
            if not found:
                fail(f"--scenes {path}: no .sumocfg files in this folder (generate some with tools/generate_scenes.py)")
            files += found
        elif path.suffix == ".sumocfg" and path.is_file():
            files.append(path)
        else:
            fail(f"--scenes {path}: not a .sumocfg file or a folder of them")
    names = [f.stem for f in files]
    twice = sorted({n for n in names if names.count(n) > 1})
    if twice:
        fail(f"--scenes: two scenes named {twice[0]} (results are kept by scene name); rename one")
    return files


def record_size(jobs: list) -> float:
    """The recordings' size [MB] for ``jobs``: each scene's run length at its cruise speed."""
    from ladfn_sumo.config import load_config
    from ladfn_sumo.recording import estimate_size, expected_seconds
    from ladfn_sumo.simulation.scenario import load_scenario

    lidar, seconds = load_config(None, {}).lidar, {}
    for job in jobs:
        if job.scenario not in seconds:
            scenario = load_scenario(job.scenario)
            seconds[job.scenario] = expected_seconds(scenario.run_length, scenario.cruise_speed)
    return sum(estimate_size(lidar, seconds[job.scenario]) for job in jobs)


def report(out: Path, methods, ranges) -> list[dict]:
    """OUT/summary.md and the comparison figures from OUT/results.csv; returns its rows."""
    from ladfn_sumo.experiments.plots import comparison_figure

    rows = sweep.read_csv(out / "results.csv")
    driven = sweep.by_estimator(rows)
    views = [(estimator, f"drift as {estimator}, the driving estimator, measured it", subset)
             for estimator, subset in driven.items()]
    views += [(f"{judge} judging {estimator}", f"drift as {judge} measured {estimator}'s drives",
               sweep.judged_rows(subset, judge)) for estimator, subset in driven.items()
              for judge in sweep.judges(subset)]
    sections = [sweep.estimators_markdown(rows)] if len(views) > 1 else []
    for k, (name, title, subset) in enumerate(views):  # each estimator's drives, then each as a judge measured them
        summary = sweep.summarise(subset)
        sections.append(f"## {name}\n\n" + sweep.summary_markdown(summary, sweep.ratios(summary)) + "\n" +
                        sweep.paired_markdown(subset))
        figure = out / ("comparison.png" if k == 0 else f"comparison_{name.replace(' ', '_')}.png")
        comparison_figure(figure, summary, [m for m in sweep.METHODS if m in methods], ranges, title)
    (out / "summary.md").write_text("\n".join(sections))
    return rows


def main(argv=None) -> None:
    interruptible()
    args = parse(argv)
    share = max(1, (os.cpu_count() or 1) // args.jobs) if args.backend == "local" else 1
    all_jobs = sweep.jobs(args.scenes, args.methods, args.ranges, args.seeds, args.odometry, share,
                          str(args.record.resolve()) if args.record else "", args.settings)
    try:
        sweep.check_jobs(all_jobs)  # once, before anything runs: not a failure a run
        sweep.claim_settings(args.out, args.settings)
        todo = sweep.pending(all_jobs, args.out)
    except LadfnError as err:
        fail(str(err))
    where = f"{args.jobs} workers" if args.backend == "local" else \
        f"Ray, {args.jobs or 'as many as the cluster takes'} at a time"
    print(f"{len(all_jobs)} runs, {len(all_jobs) - len(todo)} already done", end="")
    if args.reuse is not None:
        left = sweep.reuse(todo, args.out, args.reuse)
        print(f", {len(todo) - len(left)} with identical inputs copied from {args.reuse}", end="")
        todo = left
    print(f", {len(todo)} to run on {where}")
    if args.record is not None:
        try:
            size = record_size(todo)
        except LadfnError as err:  # a scene that cannot be read: before anything runs
            fail(str(err))
        print(f"recording the runs to do into {args.record}: about {size / 1000:.1f} GB "
              "(the runs already done are not recorded again)")
    start = time.perf_counter()
    failed = backends.run_with_progress(todo, args.out, "sweep", args.backend, args.jobs, args.address)
    wall = time.perf_counter() - start
    rows = sweep.collect(all_jobs, args.out)
    args.out.mkdir(parents=True, exist_ok=True)
    sweep.write_csv(rows, args.out / "results.csv")
    rows = report(args.out, args.methods, args.ranges)
    print(f"{len(rows)} runs in {args.out / 'results.csv'}; this invocation took {wall / 60:.1f} min")
    print((args.out / "summary.md").read_text())
    backends.exit_on_failures(failed)


if __name__ == "__main__":
    main()
