"""Where a result comes from: the commit the code ran at, the inputs a run read, the
machine and the packages.

Every run folder holds ``inputs.json``: the digest of its scene's files, the digest of the
configuration the run reads and the commit. Two runs with equal inputs are the same run
(the loop is deterministic), which is the rule a sweep resumes by and by which a variant
takes another folder's runs instead of running them again (``sweep.reuse``). A checkout
with changes to its code is ``<commit>+dirty``: its runs are never taken for another's.
"""

from __future__ import annotations

import hashlib
import json
import os
import platform
import subprocess
from functools import lru_cache
from importlib import metadata
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
DIRTY = "+dirty"
# what the reference tool writes, runs' output and the pages: changes there leave the code as committed
NOT_CODE = ("tools/reference", "results", "docs", "*.md")
PACKAGES = ("eclipse-sumo", "libsumo", "open3d", "kiss-icp", "numba", "numpy", "scipy", "torch", "stable-baselines3",
            "sb3-contrib", "highway-env", "gymnasium", "trimesh", "embreex", "pydantic")


@lru_cache(maxsize=None)
def source_commit(root: Path = ROOT) -> str:
    """The commit of the checkout the code runs from, ``+dirty`` when its code differs from
    it (files under ``NOT_CODE`` aside); outside a git checkout, the package's version."""
    def git(*args: str) -> str:
        return subprocess.run(["git", "-C", str(root), *args], capture_output=True, text=True, check=True).stdout

    try:
        head = git("rev-parse", "HEAD").strip()
        changed = git("status", "--porcelain", "--", ".", *(f":(exclude){p}" for p in NOT_CODE)).strip()
    except (OSError, subprocess.CalledProcessError):
        from ladfn_sumo import __version__

        return f"ladfn_sumo-{__version__}{DIRTY}"  # no history to name: never taken for another run
    return head + (DIRTY if changed else "")


def scene_digest(sumocfg: str | Path) -> str:
    """sha256 of the bytes of the scene's files — the .sumocfg, its network, routes and
    additional files, in that order — whatever their paths (a Ray worker unpacks them
    elsewhere)."""
    from ladfn_sumo.simulation.scenario import load_scenario

    scenario = load_scenario(sumocfg)
    digest = hashlib.sha256()
    for path in (scenario.config_path, scenario.net_file, *scenario.route_files, *scenario.additional_files):
        digest.update(hashlib.sha256(Path(path).read_bytes()).digest())
    return digest.hexdigest()


def read_configuration(data: dict) -> dict:
    """The part of an effective configuration (``dump_config``, as a dict) that its run
    reads: without the threads (hardware, not results: the loop's figures are the same on
    any number) and, for Vanilla Stanley, without the planner's keys only LADFN reads."""
    from ladfn_sumo.loop.stages import STANLEY_PLANNER_KEYS

    out = json.loads(json.dumps(data))  # a deep copy
    out.get("casting", {}).pop("threads", None)
    out.get("odometry", {}).pop("threads", None)
    if out.get("run", {}).get("method") == "stanley" and "planner" in out:
        out["planner"] = {key: out["planner"][key] for key in STANLEY_PLANNER_KEYS if key in out["planner"]}
    return out


def config_digest(data: dict) -> str:
    """sha256 of what the run reads of configuration ``data`` (``read_configuration``)."""
    text = json.dumps(read_configuration(data), sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


def run_inputs(sumocfg: str | Path, config_data: dict, commit: str | None = None) -> dict:
    """A run's ``inputs.json``: its scene's and configuration's digests and the commit."""
    return {"scene": scene_digest(sumocfg), "config": config_digest(config_data), "commit": commit or source_commit()}


def machine() -> dict:
    """The machine a folder was made on: cores, CPU model, memory, system, Python."""
    cpu = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    try:
        memory = round(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") / 2**30, 1)
    except (ValueError, OSError, AttributeError):
        memory = None
    return {"cores": os.cpu_count(), "cpu": cpu, "memory_gib": memory, "system": platform.platform(),
            "python": platform.python_version()}


def packages() -> dict[str, str | None]:
    """The installed versions of the packages the results depend on (None: not installed)."""
    out = {}
    for name in PACKAGES:
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = None
    return out
