"""The published figures: each folder of ``tools/reference``, the public commands that
make it, and its ``manifest.json`` (what made it, on which commit, configuration, machine
and packages, how long). ``tools/reference.py`` runs the commands and publishes the
folders; ``tools/reference/README.md`` is generated from the manifests.

A command is a tool's command line as a user types it, with ``{work}`` for the target's
working folder (``results/reference/<name>``, where the runs stay, so that a regeneration
resumes) and ``{work:NAME}`` for another target's (a variant reuses its base's runs
whose inputs are identical, ``--reuse``). What the commands write there is copied into
the published folder, the runs themselves are not.
"""

from __future__ import annotations

import csv
import hashlib
import json
import shutil
import sys
from collections import Counter
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
REFERENCE = ROOT / "tools" / "reference"
CONFIGS = REFERENCE / "configs"  # the variants' --config files
WORK = ROOT / "results" / "reference"
MANIFEST = "manifest.json"


@dataclass(frozen=True)
class Step:
    command: str  # as a user types it ("python tools/...", "{work}" placeholders)
    stdout: str = ""  # the file in the work folder the command's output goes to ("": the log only)


@dataclass(frozen=True)
class Target:
    name: str  # the folder under tools/reference
    what: str
    steps: tuple[Step, ...]
    files: tuple[str, ...]  # copied from the work folder into the published one
    minutes: float  # about how long it takes with --jobs 2 on two cores (--list, before a manifest says)
    base: str = ""  # the target whose runs this variant reuses (run first)
    settings: str = ""  # its --config file under CONFIGS ("": the defaults)

    def commands(self, work: Path = WORK) -> list[str]:
        """The steps' command lines with the placeholders filled in, as the manifest records them."""
        def fill(text: str) -> str:
            for name in {t.name for t in TARGETS}:
                text = text.replace(f"{{work:{name}}}", _shown(work / name))
            return text.replace("{work}", _shown(work / self.name)).replace("{configs}", _shown(CONFIGS))

        return [fill(step.command) + (f" > {_shown(work / self.name / step.stdout)}" if step.stdout else "")
                for step in self.steps]


def _shown(path: Path) -> str:
    try:
        return str(Path(path).resolve().relative_to(ROOT))
    except ValueError:
        return str(path)


SWEEP = ("results.csv", "summary.md", "comparison.png", "comparison.pdf", "comparison_loam-lidar.png",
         "comparison_loam-lidar.pdf")
JUDGED = tuple(f"comparison_{judge}_judging_{driver}.{ext}" for driver, judge in
               (("loam", "kiss"), ("loam", "loam-lidar"), ("loam-lidar", "kiss")) for ext in ("png", "pdf"))
MAP = ("results.csv", "cells.csv", "summary.md", "heatmap.png")


def _map(name: str, what: str, flags: str, minutes: float, base: str = "", settings: str = "") -> Target:
    config = f" --config {{configs}}/{settings}" if settings else ""
    reuse = f" --reuse {{work:{base}}}" if base else ""
    files = MAP + (("settings.yaml",) if settings else ())
    return Target(name, what, (Step(f"python tools/regime_map.py{flags}{config}{reuse} --jobs 2 --out {{work}}"),),
                  files, minutes, base, settings)


LONE = " --worlds lone --traffic none"
KISS_PROBES = (("no_ground", "--drop ground road sidewalk"), ("no_noise", "--lidar noise_std=0"),
               ("at_speed", "--ramp 0"), ("beams64", "--lidar channels=64,points_per_second=1200000"))
TARGETS: tuple[Target, ...] = (
    Target("paper", "the paper's comparison on scenes 1-5: 4 methods x 45/50/55 m x 3 seeds, loam and loam-lidar, "
           "each drive judged by kiss and loam-lidar",
           (Step("python tools/reproduce_paper.py --judges kiss loam-lidar --jobs 2 --out {work}"),
            Step("python tools/turn_cost.py {work}", "turn_cost.txt")), SWEEP + JUDGED + ("turn_cost.txt",), 190.0),
    Target("paper_lc3", "the same, loam, with SUMO's 3-s continuous lane changes",
           (Step("python tools/reproduce_paper.py --odometry loam --config {configs}/lc3.yaml --jobs 2 --out {work}"),),
           SWEEP[:4] + ("settings.yaml",), 27.0, settings="lc3.yaml"),
    Target("family0", "the comparison on the generated family0 (20 scenes, 45 m, seed 0), loam and loam-lidar, "
           "each drive judged by kiss and loam-lidar",
           (Step("python tools/reproduce_paper.py --scenes scenarios/family0 --seeds 1 --ranges 45 "
                 "--judges kiss loam-lidar --jobs 2 --out {work}"),
            Step("python tools/turn_cost.py {work}", "turn_cost.txt")), SWEEP + JUDGED + ("turn_cost.txt",), 95.0),
    Target("regime", "the regime map: facade band x traffic x estimator, 8 generated scenes a cell",
           (Step("python tools/regime_map.py --jobs 2 --out {work}"),
            Step("python tools/turn_cost.py {work}/runs --group '_(none|beside|between)_'", "turn_cost.txt")),
           MAP + ("turn_cost.txt",), 55.0),
    _map("regime_grow", "the map with the edge clearance growing 0.0035 m a metre driven", "", 28.0, "regime",
         "grow.yaml"),
    _map("regime_lc3", "the map's traffic cells with SUMO's 3-s continuous lane changes", " --traffic beside between",
         42.0, settings="lc3.yaml"),
    _map("regime_long", "the map's no-traffic cells at 22-28 m with runs of 300-500 m",
         " --traffic none --bands 22-24 26-28 --run 300-500", 11.0),
    _map("lone", "the lone world (one facade row, nothing else): 18-20, 22-24, 26-28 m",
         LONE + " --bands 18-20 22-24 26-28", 12.0),
    _map("lone_seed1", "the lone world at 22-24 m, family seed 1", LONE + " --bands 22-24 --seed 1", 4.0),
    _map("lone_hold0", "the lone world with no start hold", LONE + " --bands 18-20 22-24 26-28", 8.0, "lone",
         "hold0.yaml"),
    _map("lone_hold0_seed1", "the lone world at 22-24 m, family seed 1, no start hold",
         LONE + " --bands 22-24 --seed 1", 3.0, "lone_seed1", "hold0.yaml"),
    _map("lone_long", "the lone world at 22-24 m, runs of 300-500 m", LONE + " --bands 22-24 --run 300-500", 6.0),
    _map("lone_long_seed1", "the same, family seed 1", LONE + " --bands 22-24 --run 300-500 --seed 1", 6.0),
    _map("lone_long_edge15", "the long lone runs with a 1.5 m edge clearance", LONE + " --bands 22-24 --run 300-500",
         6.0, "lone_long", "edge15.yaml"),
    _map("lone_long_edge15_seed1", "the same, family seed 1", LONE + " --bands 22-24 --run 300-500 --seed 1", 6.0,
         "lone_long_seed1", "edge15.yaml"),
    _map("lone_long_grow", "the long lone runs with the edge clearance growing 0.0035 m a metre",
         LONE + " --bands 22-24 --run 300-500", 6.0, "lone_long", "grow.yaml"),
    _map("lone_long_grow_seed1", "the same, family seed 1", LONE + " --bands 22-24 --run 300-500 --seed 1", 6.0,
         "lone_long_seed1", "grow.yaml"),
    Target("closeness", "open-loop drift against the facades' distance, lane centre and hugging, loam and loam-lidar",
           (Step("python tools/closeness_curve.py --jobs 2 --out {work}"),), ("curve.csv", "summary.md", "curve.png"),
           15.0),
    Target("calibration", "the estimators open loop on the purpose-built stretches (a)-(l), 3 seeds",
           (Step("python tools/calibrate_odometry.py --jobs 2 --out {work}"),), ("drives.csv", "summary.md"), 30.0),
    Target("calibration_kiss", "KISS-ICP open loop on the stretches (a)-(l), 3 seeds: the library's double downsample "
           "and the sparse-sensor single one", (Step("python tools/calibrate_odometry.py --backends kiss --variant "
                                                      "kiss-sparse:kiss.sparse=true --jobs 2 --out {work}"),),
           ("drives.csv", "summary.md"), 24.0),
    Target("kiss_probes", "what KISS-ICP's drift comes from: stretches (a), (c), (h) without the ground's returns, "
           "without range noise, at speed from the start, with a 64-beam sensor",
           tuple(Step(f"python tools/calibrate_odometry.py --backends kiss --stretches a c h {flags} --jobs 2",
                      f"{name}.md") for name, flags in KISS_PROBES),
           tuple(f"{name}.md" for name, _ in KISS_PROBES), 10.0),
    Target("junctions", "30 seeded routes through signalled junctions, 4 methods, oracle and loam",
           (Step("python tools/junction_benchmark.py --jobs 2 --out {work}"),), ("results.csv", "summary.md"), 105.0),
    Target("planner_mdp", "the planners in their MDP: 1000 seeded states a variant",
           (Step("python tools/eval_planner.py", "summary.md"),), ("summary.md",), 6.0),
    Target("planner_loop", "the planners in the closed loop: 100 seeded traffic situations, oracle odometry",
           (Step("python tools/eval_planner.py --closed-loop --count 100 --seed 0 --jobs 2 --out {work}"),),
           ("summary.md", "rows.json"), 30.0),
    Target("bench_lidar", "what a sweep costs per casting engine, scene 3 with its traffic (a machine's speed)",
           (Step("python tools/bench_lidar.py", "bench_lidar.txt"),), ("bench_lidar.txt",), 2.0),
    Target("bench_loop", "the loop's cost per stage, scene 3, LADFN, loam (the fused graph) and loam-lidar side by "
           "side, each also judged by kiss and loam-lidar (a machine's speed)",
           (Step("python tools/bench_loop.py --estimators loam loam-lidar --judges kiss loam-lidar",
                 "bench_loop.txt"),),
           ("bench_loop.txt",), 3.0),
)
BY_NAME = {t.name: t for t in TARGETS}


def ordered(names) -> list[Target]:
    """The targets named, in TARGETS' order: a base before the variants that reuse its runs."""
    return [t for t in TARGETS if t.name in set(names)]


def manifest(folder: Path) -> dict | None:
    path = Path(folder) / MANIFEST
    return json.loads(path.read_text()) if path.is_file() else None


def configuration(target: Target) -> tuple[str, str]:
    """The effective configuration the target's runs start from (the defaults, with its
    --config file on top; each run sets its method, filter, seed, range and estimator on
    top of that), as YAML, and that text's sha256."""
    from ladfn_sumo.config import dump_config, load_config

    text = dump_config(load_config(CONFIGS / target.settings if target.settings else None))
    return text, hashlib.sha256(text.encode()).hexdigest()


def runs_provenance(results: Path) -> dict:
    """From a sweep's results.csv: how many runs, made on which commits, how many reused."""
    if not results.is_file():
        return {}
    with open(results, newline="") as handle:
        rows = list(csv.DictReader(handle))
    commits = Counter(r.get("commit") or "unrecorded" for r in rows)
    return {"count": len(rows), "commits": dict(sorted(commits.items())),
            "reused": sum(bool(r.get("reused_from")) for r in rows)}


def publish(target: Target, work: Path, dest: Path, record: dict) -> Path:
    """Copy the target's files from ``work`` into ``dest`` (tools/reference/<name>) with its
    manifest (``record``: commands, commit, times, ...), replacing what was there only once
    everything is staged; returns ``dest``."""
    from ladfn_sumo.experiments.outputs import write_json
    from ladfn_sumo.experiments.provenance import machine, packages

    missing = [name for name in target.files if not (work / name).is_file()]
    if missing:
        raise FileNotFoundError(f"{work}: the commands wrote no {', '.join(missing)}")
    staging = dest.parent / f".{dest.name}.partial"
    shutil.rmtree(staging, ignore_errors=True)
    staging.mkdir(parents=True)
    for name in target.files:
        shutil.copy2(work / name, staging / name)
    text, digest = configuration(target)
    (staging / "config.yaml").write_text(text)
    write_json(staging / MANIFEST, {
        "target": target.name, "what": target.what, "regenerated": True, **record,
        "configuration": {"file": "config.yaml", "sha256": digest, "settings": target.settings or None},
        "runs": runs_provenance(work / "results.csv"), "reused_base": target.base or None,
        "files": list(target.files), "machine": machine(), "packages": packages(),
        "python": sys.version.split()[0]})
    old = dest.parent / f".{dest.name}.old"
    shutil.rmtree(old, ignore_errors=True)
    if dest.exists():
        dest.rename(old)
    staging.rename(dest)
    shutil.rmtree(old, ignore_errors=True)
    return dest


def readme(reference: Path = REFERENCE) -> str:
    """tools/reference/README.md: one line a folder — what, the command, the commit, the
    wall time — from the manifests."""
    lines = ["# Published figures", "",
             "Generated by `python tools/reference.py` from each folder's `manifest.json` (do not edit). Every folder "
             "is made by the commands listed; `python tools/reference.py --only NAME` makes it again on the current "
             "commit (its runs under `results/reference/NAME`).", "",
             "| folder | what | command | commit | wall time |", "|---|---|---|---|---|"]
    for target in TARGETS:
        held = manifest(reference / target.name)
        if held is None:
            continue
        if held.get("regenerated"):
            commit, wall = f"`{held['commit'][:10]}`", f"{held['wall_s'] / 60:.1f} min"
        else:
            commit = "stitched: " + ", ".join(f"`{part['commit'][:7]}`" for part in held.get("stitched", []))
            wall = "not yet regenerated"
        commands = "<br>".join(f"`{c}`" for c in held["commands"]).replace("|", "\\|")  # a table's cell
        lines.append(f"| [{target.name}]({target.name}/) | {target.what} | {commands} | {commit} | {wall} |")
    return "\n".join(lines) + "\n"
