#!/usr/bin/env python
"""Evaluate planners, in their MDP or in the closed loop.

In the MDP (default): the shipped PPO model of each MDP variant (``vehicle``, the
default, and ``paper``) against three baselines on 1 000 seeded initial states of
``ladfn-waypoint-v0``: success rate (no collision, no road departure), mean return and
the mean per-episode reward terms.

    python tools/eval_planner.py [--episodes 1000]
    python tools/eval_planner.py --model runs/ppo_masked.zip    # adds a model you trained (its card names its variant)

In the closed loop (--closed-loop): a seeded family of SUMO traffic situations
(``ladfn_sumo.scenes.situations``: 60-100 m, 1-3 cars and vans ahead, beside and
behind, 2-4 lanes, straight and curved, slower and faster than the ego, some changing
lanes, all from rest), each driven by the shipped PPO planner, the MDP's greedy and
keep-lane baselines (as ladfn's waypoint choosers) and Vanilla Stanley, with the
``oracle`` odometry. Reports collisions, road departures, mean speed, the smallest
box-to-box gap and the time to goal, and every failure with the command that reruns it.

    python tools/eval_planner.py --closed-loop --count 100 --seed 0 --jobs 2 --out results/planner_benchmark

Finished runs are kept in --out and skipped by a second invocation.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

from ladfn_sumo.errors import LadfnError, check_numbers, fail, interrupted, interruptible


def parse(argv=None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--episodes", type=int, default=1000, help="MDP: seeded initial states")
    parser.add_argument("--model", type=Path, action="append", default=[],
                        help="another model to evaluate (repeatable)")
    parser.add_argument("--closed-loop", action="store_true", help="the closed-loop benchmark instead of the MDP")
    parser.add_argument("--count", type=int, default=100, help="closed loop: situations in the family")
    parser.add_argument("--seed", type=int, default=0, help="closed loop: the family's seed")
    parser.add_argument("--jobs", type=int, default=2, help="closed loop: runs at once")
    parser.add_argument("--policies", nargs="+", default=None, metavar="LABEL",
                        help="closed loop: a subset of: PPO, greedy, keep-lane, 'Vanilla Stanley'")
    parser.add_argument("--smoothing", type=float, default=None, metavar="LAM",
                        help="closed loop: planner.smoothing for the ladfn policies (default: its default)")
    parser.add_argument("--out", type=Path, default=ROOT / "results" / "planner_benchmark", help="closed loop: results")
    args = parser.parse_args(argv)
    check_numbers(args, episodes=(">=", 1), count=(">=", 1), seed=(">=", 0), jobs=(">=", 1), smoothing=(">=", 0))
    if args.episodes <= 0 or args.count <= 0 or args.jobs <= 0:
        fail(f"--episodes {args.episodes} / --count {args.count} / --jobs {args.jobs}: all must be positive")
    for path in args.model:
        if not path.is_file():
            fail(f"{path}: no such model file (train one with python tools/train_planner.py --out ...)")
    return args


def mdp_tables(args) -> None:
    from ladfn_sumo.planning.evaluate import (
        TERMS,
        evaluate,
        greedy,
        keep_lane,
        plan_smoothness,
        ppo_policy,
        random_policy,
    )
    from ladfn_sumo.planning.planner import DEFAULT_MODEL, PAPER_MODEL, Planner, PlannerConfig, model_variant
    from ladfn_sumo.planning.training import load_model

    models = [DEFAULT_MODEL, PAPER_MODEL, *args.model]
    for variant in ("vehicle", "paper"):
        policies = {}
        for path in models:
            if not path.is_file() or model_variant(path) != variant:
                continue
            model = load_model(path)
            name = "shipped" if path in (DEFAULT_MODEL, PAPER_MODEL) else path.stem
            policies[f"{type(model).__name__} ({name})"] = ppo_policy(model)
            if variant == "vehicle" and type(model).__name__ == "MaskablePPO":  # as the runtime planner acts
                steps = PlannerConfig().stop_steps
                policies[f"{type(model).__name__} ({name}), with the planner's stop check"] = ppo_policy(model, steps)
        policies.update({"keep-lane": keep_lane, "greedy one-step": greedy, "random": random_policy(0)})
        print(f"\nthe {variant} MDP: {args.episodes} seeded initial states (seeds 0..{args.episodes - 1})\n")
        print("| policy | success % | mean return | " + " | ".join(TERMS) + " |")
        print("|---|---|---|" + "---|" * len(TERMS))
        for name, policy in policies.items():
            ev = evaluate(policy, episodes=args.episodes, seed=0, config={"variant": variant})
            terms = " | ".join(f"{ev.terms[t]:.2f}" for t in TERMS)
            print(f"| {name} | {100 * ev.success_rate:.1f} | {ev.mean_return:.2f} | {terms} |")
    print("\nwhat the loop's smoothing (trackable_waypoints, lam 10, 0.2 m/m) still does to each shipped model's "
          f"plans, from the first state of the same {args.episodes} episodes:\n")
    print("| model | sideways reversals a plan | plans with a zig-zag | largest shift by the smoothing, p95 |")
    print("|---|---|---|---|")
    for variant in ("vehicle", "paper"):
        smooth = plan_smoothness(Planner(PlannerConfig(variant=variant)), args.episodes)
        print(f"| {variant} | {smooth.reversals:.2f} | {100 * smooth.zigzag_share:.1f} % | {smooth.moved_p95:.2f} m |")


def closed_loop(args) -> None:
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    from ladfn_sumo.experiments import benchmark, workers
    from ladfn_sumo.scenes import situations
    from ladfn_sumo.scenes.road import netconvert as find_netconvert

    labels = args.policies or list(benchmark.POLICIES)
    unknown = [label for label in labels if label not in benchmark.POLICIES]
    if unknown:
        fail(f"--policies {' '.join(unknown)}: not one of {', '.join(benchmark.POLICIES)}")
    if len(args.model) > 1:
        fail("--model: the closed loop takes one PPO model at a time")
    model = str(args.model[0].resolve()) if args.model else None
    netconvert = find_netconvert()
    family, jobs = [], []
    for k in range(args.count):
        situation = situations.draw(args.seed, k)
        folder = args.out / "situations" / situation.name
        sumocfg = folder / f"{situation.name}.sumocfg"
        if not sumocfg.is_file():
            situations.write(situation, folder, netconvert)
        family.append(situation)
        jobs += [benchmark.BenchJob(str(sumocfg), situation.name, label, model, smoothing=args.smoothing)
                 for label in labels]
    (args.out / "situations.txt").write_text(f"family seed {args.seed}, {args.count} situations\n"
                                             + "".join(s.describe() + "\n" for s in family))
    todo = [job for job in jobs if not benchmark.done(job, args.out)]
    print(f"{len(family)} situations (family seed {args.seed}) x {len(labels)} policies: {len(jobs)} runs, "
          f"{len(jobs) - len(todo)} already done, {len(todo)} to run on {args.jobs} workers")
    start, errors = time.perf_counter(), []
    with Progress(TextColumn("[bold]benchmark"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn()) as bar:
        task = bar.add_task("runs", total=len(todo))

        def report(result) -> None:
            job, metrics, error = result
            if metrics is None:
                errors.append((job, error))
            bar.advance(task)

        try:
            workers.execute(todo, args.out, args.jobs, report, benchmark.run_bench_job)
        except KeyboardInterrupt:
            bar.stop()
            interrupted("the finished runs are kept; run the same command again to resume")
    rows, failures = benchmark.summarise(jobs, args.out)
    text = (f"Closed-loop planner benchmark: {len(family)} situations of family seed {args.seed} "
            f"(python tools/eval_planner.py --closed-loop --count {args.count} --seed {args.seed}), oracle odometry\n\n"
            + benchmark.table(rows))
    if failures:
        text += "\nfailures (rerun each with its command):\n" + "".join(
            f"- {job.label}, {job.situation}: {why}\n  {job.command()}\n" for job, why in failures)
    (args.out / "summary.md").write_text(text)
    (args.out / "rows.json").write_text(json.dumps([r.__dict__ for r in rows], indent=2) + "\n")
    print(text + f"\nthis invocation took {(time.perf_counter() - start) / 60:.1f} min; {args.out / 'summary.md'}")
    for job, error in errors:
        print(f"FAILED: {job.folder}\n{error}", file=sys.stderr)
    if errors:
        sys.exit(1)


def main(argv=None) -> None:
    interruptible()
    args = parse(argv)
    try:
        closed_loop(args) if args.closed_loop else mdp_tables(args)
    except LadfnError as err:
        fail(str(err))


if __name__ == "__main__":
    main()
