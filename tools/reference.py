#!/usr/bin/env python
"""Regenerate the published figures: every folder of tools/reference from scratch on the
current commit, each by the public commands a user would type (the sweep, the regime map
and its variants, the closeness curve, the calibration, the junction and planner
benchmarks, bench_loop), with its manifest.json; then tools/reference/README.md.

    python tools/reference.py --list                     # each folder: its commands, last commit and wall time
    python tools/reference.py                            # all of them (about 8 hours on two cores)
    python tools/reference.py --only closeness family0   # those two

The runs stay in results/reference/<folder> (--work), so an interrupted regeneration
resumes where it stopped: a finished folder whose manifest names this commit and these
commands is skipped (--again: made anew), and a half-done one's tool skips its finished
runs. A variant of LADFN's settings takes Vanilla Stanley's runs from its base folder's
work by the rule that their inputs are identical (the tools' --reuse). It refuses to
publish from a checkout with uncommitted changes to its code: a folder names the commit
that made it. Each command's output goes to results/reference/<folder>.log.
"""

from __future__ import annotations

import argparse
import json
import shlex
import signal
import subprocess
import sys
import time
from datetime import datetime, timezone
from pathlib import Path

from ladfn_sumo.errors import fail, interrupted, interruptible
from ladfn_sumo.experiments import published
from ladfn_sumo.experiments.provenance import DIRTY, source_commit

CLOCK = ".clock.json"


def parse(argv=None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--list", action="store_true", help="each folder, its commands, its last commit and wall time")
    parser.add_argument("--only", nargs="+", metavar="NAME", default=None, help="these folders (default: all)")
    parser.add_argument("--again", action="store_true", help="make the folders anew even where they are current")
    parser.add_argument("--work", type=Path, default=published.WORK, help="where the runs go (default: %(default)s)")
    args = parser.parse_args(argv)
    names = args.only or [t.name for t in published.TARGETS]
    unknown = [n for n in names if n not in published.BY_NAME]
    if unknown:
        fail(f"--only {unknown[0]}: no such folder; python tools/reference.py --list names them")
    args.targets = published.ordered(names)
    return args


def listing() -> str:
    lines = ["| folder | commands | last made | wall time |", "|---|---|---|---|"]
    for target in published.TARGETS:
        held = published.manifest(published.REFERENCE / target.name) or {}
        if held.get("regenerated"):
            made, wall = f"{held['commit'][:10]} ({held['finished'][:10]})", f"{held['wall_s'] / 60:.1f} min"
        else:
            made = "stitched, not regenerated" if held else "never"
            wall = f"about {target.minutes:g} min"
        commands = "<br>".join(target.commands()).replace("|", "\\|")  # a table's cell
        lines.append(f"| {target.name} | {commands} | {made} | {wall} |")
    return "\n".join(lines)


def current(target: published.Target, commit: str, work: Path) -> bool:
    held = published.manifest(published.REFERENCE / target.name) or {}
    return bool(held.get("regenerated")) and held.get("commit") == commit and held.get("commands") == \
        target.commands(work)


def run(argv: list[str], stdout, stderr) -> int:
    """The command's exit status. Stopped (Ctrl-C or SIGTERM), it is given the time to stop
    as the tools do — a Ctrl-C at a terminal reaches it too; else it is sent SIGTERM — never killed."""
    child = subprocess.Popen(argv, cwd=published.ROOT, stdout=stdout, stderr=stderr)
    try:
        return child.wait()
    except KeyboardInterrupt:
        try:
            child.wait(timeout=2.0)
        except subprocess.TimeoutExpired:
            child.send_signal(signal.SIGTERM)
            child.wait()
        raise


def make(target: published.Target, work: Path, commit: str) -> float:
    """Run the target's commands into its work folder and publish it; returns the wall time
    spent making it, interrupted invocations included."""
    folder = work / target.name
    folder.mkdir(parents=True, exist_ok=True)
    clock = folder / CLOCK  # the making's start and wall time so far, across interrupted invocations
    held = json.loads(clock.read_text()) if clock.is_file() else {"started": datetime.now(timezone.utc).isoformat(),
                                                                   "wall_s": 0.0}
    start = time.perf_counter()
    try:
        run_steps(target, work, folder)
    finally:
        held["wall_s"] += time.perf_counter() - start
        clock.write_text(json.dumps(held) + "\n")
    if missing := [name for name in target.files if not (folder / name).is_file()]:
        fail(f"{target.name}: its commands wrote no {', '.join(missing)} into {folder}; the target's files are wrong "
             "(ladfn_sumo/experiments/published.py)")
    published.publish(target, folder, published.REFERENCE / target.name, {
        "commands": target.commands(work), "commit": commit, "dirty": False, "started": held["started"],
        "finished": datetime.now(timezone.utc).isoformat(), "wall_s": round(held["wall_s"], 1)})
    clock.unlink()  # published: the next making starts its own clock
    return held["wall_s"]


def run_steps(target: published.Target, work: Path, folder: Path) -> None:
    """The target's commands, in order, into ``folder`` (a failed one: one line, exit 2)."""
    with open(work / f"{target.name}.log", "a") as log:
        for step, command in zip(target.steps, target.commands(work)):
            argv = shlex.split(command.split(" > ")[0])
            argv[0] = sys.executable
            log.write(f"\n$ {command}\n")
            log.flush()
            output = open(folder / step.stdout, "w") if step.stdout else log
            try:
                status = run(argv, output, log)
            finally:
                if step.stdout:
                    output.close()
            if status == 130:
                raise KeyboardInterrupt
            if status != 0:
                fail(f"{target.name}: `{command}` ended with status {status}; its output is in "
                     f"{work / f'{target.name}.log'} (run the same command again to resume)")


def main(argv=None) -> None:
    interruptible()
    args = parse(argv)
    if args.list:
        print(listing())
        return
    commit = source_commit()
    if commit.endswith(DIRTY):
        fail("the checkout has uncommitted changes to its code (git status); commit them first: a published "
             "folder names the commit that made it")
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    todo = [t for t in args.targets if args.again or not current(t, commit, args.work)]
    print(f"{len(args.targets)} folders, {len(args.targets) - len(todo)} current on {commit[:10]}, {len(todo)} to make "
          f"(about {sum(t.minutes for t in todo) / 60:.1f} h); output in {args.work}/<folder>.log")
    try:
        with Progress(TextColumn("[bold]reference {task.description}"), BarColumn(), MofNCompleteColumn(),
                      TimeElapsedColumn()) as bar:
            task = bar.add_task("", total=len(todo))
            for target in todo:
                bar.update(task, description=target.name)
                wall = make(target, args.work, commit)
                bar.console.print(f"{target.name}: {wall / 60:.1f} min -> tools/reference/{target.name}/")
                (published.REFERENCE / "README.md").write_text(published.readme())
                bar.advance(task)
    except KeyboardInterrupt:
        interrupted("the folders made so far are published; run the same command again to resume")
    (published.REFERENCE / "README.md").write_text(published.readme())


if __name__ == "__main__":
    main()
