"""The sweep on a Ray cluster: every run a task whose results travel back to the driver.

A worker node shares nothing with the driver but the Ray cluster: not its disk, not its
paths. So the driver ships

* the code and the shipped planner model once, as the ``runtime_env``'s working
  directory (the project's root, without ``.git``, ``.venv``, results and bytecode),
  with numba's compiled kernels (``__pycache__/*.nbi``, ``*.nbc``: numba keys them by
  the source's content and the CPU, so a node like the driver's loads them instead of
  compiling for a minute; any other node compiles once, as ``make setup`` does);
* each run's scenario with its task, as the bytes of the ``.sumocfg`` and the files it
  names, laid out below their common folder (a user's road outside the project works);

and the task runs in a temporary folder of the worker's own, returns the metrics and
every file of the run's folder as bytes, and keeps nothing. The driver alone writes the
results, resumes and aggregates, exactly as with the local backend; the files are the
same bytes (``timing.json`` aside, which holds wall times).

The nodes need the project's dependencies installed (the environment ``make setup``
builds); Ray ships the project itself.
"""

from __future__ import annotations

import os
import shutil
import socket
import tempfile
import traceback
from dataclasses import dataclass, replace
from pathlib import Path

from ladfn_sumo.experiments import sweep

ROOT = Path(__file__).resolve().parents[2]  # the project: ladfn_sumo/ and what it loads at run time
EXCLUDES = [".git", ".venv", "results", "runs", "*.pyc", "*.egg-info", ".pytest_cache", "build"]


@dataclass(frozen=True)
class Bundle:
    """A scenario as bytes: the ``.sumocfg``'s path and every file, relative to their common folder."""

    config: str
    files: tuple[tuple[str, bytes], ...]

    def unpack(self, folder: Path) -> Path:
        for name, data in self.files:
            (folder / name).parent.mkdir(parents=True, exist_ok=True)
            (folder / name).write_bytes(data)
        return folder / self.config


def bundle(config_path: str | Path) -> Bundle:
    """The scenario's ``.sumocfg`` and the network, route and additional files it names."""
    from ladfn_sumo.simulation.scenario import load_scenario

    scenario = load_scenario(config_path)
    paths = [Path(p).resolve() for p in (scenario.config_path, scenario.net_file, *scenario.route_files,
                                         *scenario.additional_files)]
    base = Path(os.path.commonpath([p.parent for p in paths]))
    files = tuple(sorted({str(p.relative_to(base)): p.read_bytes() for p in paths}.items()))
    return Bundle(str(paths[0].relative_to(base)), files)


@dataclass(frozen=True)
class Outcome:
    """What a task returns: the job as the driver sent it, its metrics and files, or the error."""

    job: sweep.Job
    metrics: dict | None
    files: tuple[tuple[str, bytes], ...]
    error: str | None
    node: str  # the host and Ray node that ran it


def run_remote(job: sweep.Job, scene: Bundle) -> Outcome:
    """A Ray task's body: the run in a scratch folder of this worker, its folder returned as bytes."""
    import ray

    node = f"{socket.gethostname()}:{ray.get_runtime_context().get_node_id()[:8]}"
    error = None
    for _ in range(2):  # a crashed run is retried once, then reported (as the local backend does)
        scratch = Path(tempfile.mkdtemp(prefix="ladfn_run."))
        try:
            local = replace(job, scenario=str(scene.unpack(scratch / "scene")))
            metrics = sweep.run_job(local, scratch / "out")
            folder = scratch / "out" / job.folder
            files = tuple((name, (folder / name).read_bytes()) for name in sorted(os.listdir(folder)))
            return Outcome(job, metrics, files, None, node)
        except Exception:
            error = traceback.format_exc(limit=3)
        finally:
            shutil.rmtree(scratch, ignore_errors=True)
    return Outcome(job, None, (), error, node)


def runtime_env(out: Path) -> dict:
    """Ship the project (code and the shipped model) as the workers' working directory."""
    excludes = list(EXCLUDES)
    try:  # a results folder inside the project is not code
        excludes.append(str(Path(out).resolve().relative_to(ROOT)))
    except ValueError:
        pass
    return {"working_dir": str(ROOT), "excludes": excludes}


def execute(todo: list[sweep.Job], out: Path, jobs: int, address: str | None, report) -> list[Outcome]:
    """Run ``todo`` as Ray tasks (one CPU each; at most ``jobs`` in flight, 0: as many as the
    cluster takes) and write each result on the driver as it arrives."""
    import ray

    from ladfn_sumo.experiments.report import write_files

    # Ray leaves out __pycache__ (its default excludes, and .gitignore's): EXCLUDES alone says what stays behind
    os.environ["RAY_RUNTIME_ENV_IGNORE_GITIGNORE"] = "1"
    os.environ["RAY_OVERRIDE_RUNTIME_ENV_DEFAULT_EXCLUDES"] = ""
    ray.init(address=address, runtime_env=runtime_env(out), logging_level="ERROR", log_to_driver=False)
    task = ray.remote(num_cpus=1, max_calls=1)(run_remote)  # a fresh worker process a run: libsumo holds one simulation
    scenes: dict[str, ray.ObjectRef] = {}
    queue, pending, outcomes = list(todo), {}, []
    try:
        while queue or pending:
            while queue and (jobs <= 0 or len(pending) < jobs):
                job = queue.pop(0)
                if job.scenario not in scenes:
                    scenes[job.scenario] = ray.put(bundle(job.scenario))
                pending[task.remote(replace(job, threads=1), scenes[job.scenario])] = job  # one CPU, one thread
            ready, _ = ray.wait(list(pending), num_returns=1)
            job = pending.pop(ready[0])
            try:
                outcome = replace(ray.get(ready[0]), job=job)
            except ray.exceptions.RayError as err:  # the worker itself died (killed, out of memory)
                outcome = Outcome(job, None, (), str(err).splitlines()[0], "?")
            if outcome.metrics is not None:
                write_files(out / job.folder, dict(outcome.files))
            outcomes.append(outcome)
            report((job, outcome.metrics, outcome.error))
    finally:
        for ref in pending:
            ray.cancel(ref, force=True)
        ray.shutdown()
    return outcomes
