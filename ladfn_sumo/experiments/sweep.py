"""The paper's comparison (§VI, Fig. 5): scenes x methods x LIDAR ranges x seeds.

Each run is one closed-loop experiment in its own worker process (libsumo runs one
simulation per process) writing its own results folder; a run whose ``metrics.json``
exists is done, so a second invocation skips it (resumable) — if its inputs are the job's
(``pending``: a folder holding a run of other settings or another scene is refused). A
variant takes the runs whose inputs are identical from a base folder instead of running
them (``reuse``). A crashed run is retried once, then reported. ``results.csv`` holds a row
a run; the summary gives mean +- std over seeds and the LADFN / Vanilla Stanley ratios per
scene and range.
"""

from __future__ import annotations

import csv
import json
import shutil
import traceback
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ladfn_sumo.errors import ConfigError, caused_by_interrupt

METHODS = {  # label -> (method, filter)
    "Vanilla Stanley": ("stanley", False),
    "Vanilla Stanley + F": ("stanley", True),
    "LADFN": ("ladfn", False),
    "LADFN + F": ("ladfn", True),
}
RANGES = (45.0, 50.0, 55.0)
METRICS = ("avg_drift_m", "final_drift_m", "yaw_offset_deg", "after_start_final_drift_m")
COLUMNS = ("scene", "label", "method", "filter", "lidar_range_m", "seed", "odometry", "avg_drift_m", "final_drift_m",
           "yaw_offset_deg", "ape_rmse_m", "distance_m", "collision", "end_reason", "duration_s",
           "after_start_avg_drift_m", "after_start_final_drift_m", "collided_with", "world_overlaps", "ape_xy_rmse_m",
           "commit", "reused_from")  # the run's provenance (its inputs.json): the code's commit, a base it came from
JUDGED = ("avg_drift_m", "final_drift_m", "yaw_offset_deg", "ape_xy_rmse_m", "lost")  # a judge's, as judge_<name>_<key>
FLOATS = ("lidar_range_m", "avg_drift_m", "final_drift_m", "yaw_offset_deg", "ape_rmse_m", "distance_m", "duration_s",
          "after_start_avg_drift_m", "after_start_final_drift_m", "ape_xy_rmse_m")
DEPARTURE = "road departure"  # the end_reason of a run that left the road
GOAL = "goal"  # the end_reason of a run that reached its goal
RESAMPLES = 4000  # bootstrap resamples of the paired ratios (seeded: the same rows give the same interval)


@dataclass(frozen=True)
class Job:
    scenario: str  # path of the .sumocfg
    scene: str
    label: str  # one of METHODS
    lidar_range: float
    seed: int
    odometry: str  # an estimator of odometry.base.ESTIMATORS: loam (with the IMU), loam-lidar (the paper's), kiss
    threads: int = 0  # the worker's share of the cores for casting and pairing (0: all)
    record: str = ""  # a folder: the run's recording (--record) goes to record/<folder>; "": none
    settings: str = ""  # a run configuration's YAML under the job's own settings (``--config``); "": the defaults
    commit: str = ""  # the driver's checkout (provenance.source_commit); "": the worker's own

    @property
    def folder(self) -> str:
        method, filtered = METHODS[self.label]
        return f"{self.scene}/{self.odometry}/{method}{'_f' if filtered else ''}/r{self.lidar_range:g}/s{self.seed}"


def jobs(scenarios: list[Path], labels, ranges, seeds: int, odometries, threads: int = 0, record: str = "",
         settings: str = "") -> list[Job]:
    from ladfn_sumo.experiments.provenance import source_commit

    commit = source_commit()
    return [Job(str(s), s.stem, label, float(r), seed, odo, threads, record, settings, commit)
            for s in scenarios for odo in odometries for label in labels for r in ranges for seed in range(seeds)]


def read_settings(path: Path | None, judges: list[str] | None = None) -> str:
    """A ``--config`` file as the sweep's ``settings``: checked whole as a run configuration (a
    ConfigError naming the file), then written back canonically, so the same settings are the
    same text whatever the file's comments and order; ``judges`` (``--judges``) go on top as
    ``odometry.judges``. None and no judges: the defaults, ""."""
    if path is None and not judges:
        return ""
    import yaml

    from ladfn_sumo.config import layered, load_config

    data = {}
    if path is not None:
        load_config(path)
        data = yaml.safe_load(Path(path).read_text()) or {}
    if judges:
        data = layered(data, {"odometry": {"judges": list(judges)}})
        load_config(None, data)
    return yaml.safe_dump(data, sort_keys=True)


def claim_settings(out: Path, settings: str, flag: str = "--config") -> None:
    """``out``'s runs are named by scene, method, estimator, range and seed only, so a folder
    holds the runs of one set of settings: a ``--config`` is written there first
    (``settings.yaml``) and another, or the defaults, is refused later (a LadfnError); a
    folder of runs made with the defaults takes no ``--config``."""
    from ladfn_sumo.errors import LadfnError
    from ladfn_sumo.experiments.outputs import write_atomic

    path = Path(out) / "settings.yaml"
    if path.is_file():
        if path.read_text() != settings:
            given = f"{flag} given now" if settings else "the defaults"
            raise LadfnError(f"--out {out}: its runs were made with the settings in {path.name}, not {given}; "
                             "give another --out")
        return
    if not settings:
        return
    if Path(out).is_dir() and next(Path(out).rglob("metrics.json"), None) is not None:
        raise LadfnError(f"--out {out}: holds runs made with the default settings; give another --out for {flag}")
    write_atomic(path, settings)


def job_config(job: Job):
    """The run's configuration: its method, filter, seed, range, estimator and threads on top
    of the sweep's ``settings`` (a ConfigError for settings out of range)."""
    from ladfn_sumo.config import load_config
    from ladfn_sumo.odometry.base import estimator_settings

    method, filtered = METHODS[job.label]
    own = {"run": {"method": method, "filter": filtered, "seed": job.seed}, "lidar": {"range": job.lidar_range},
           "casting": {"threads": job.threads}, "odometry": estimator_settings(job.odometry, job.threads)}
    if not job.settings:
        return load_config(None, own)
    import yaml

    from ladfn_sumo.config import layered

    return load_config(None, layered(yaml.safe_load(job.settings) or {}, own))


def check_jobs(jobs: list[Job]) -> None:
    """Every distinct setting of ``jobs`` valid, checked once before any runs (a ConfigError)."""
    seen = set()
    for job in jobs:
        key = (job.label, job.lidar_range, job.odometry)
        if key not in seen:
            seen.add(key)
            try:
                job_config(job)
            except ConfigError as err:
                raise ConfigError(f"--ranges {job.lidar_range:g}, --odometry {job.odometry}: {err}") from None


def run_job(job: Job, out: Path) -> dict:
    """One closed-loop run into ``out / job.folder``; returns its metrics."""
    from ladfn_sumo.config import dump_config
    from ladfn_sumo.experiments.provenance import run_inputs
    from ladfn_sumo.experiments.report import write_results
    from ladfn_sumo.loop import ClosedLoop
    from ladfn_sumo.simulation.scenario import load_scenario

    config = job_config(job)
    record = Path(job.record) / job.folder if job.record else None
    if record is not None and record.exists():  # a recording of a run whose results were never written: redone
        shutil.rmtree(record)
    result = ClosedLoop(load_scenario(job.scenario), config, record).run()
    inputs = run_inputs(job.scenario, config.model_dump(mode="json"), job.commit or None)
    write_results(out / job.folder, result, dump_config(config), inputs)
    return result.metrics


def run_job_safely(job: Job, out: Path) -> tuple[Job, dict | None, str | None]:
    """A worker's entry: (job, metrics) or (job, None, the error's last lines), tried twice."""
    error = None
    for _ in range(2):
        try:
            return job, run_job(job, out), None
        except Exception as err:  # a crashed run is retried once, then reported; a stopped one is not retried
            if caused_by_interrupt(err):
                raise KeyboardInterrupt from err
            error = traceback.format_exc(limit=3)
    return job, None, error


def job_inputs(job: Job, scenes: dict | None = None) -> tuple[str, str]:
    """(scene digest, configuration digest) of the run ``job`` would make; ``scenes``
    caches the scene digests by path."""
    from ladfn_sumo.experiments.provenance import config_digest, scene_digest

    scenes = {} if scenes is None else scenes
    if job.scenario not in scenes:
        scenes[job.scenario] = scene_digest(job.scenario)
    return scenes[job.scenario], config_digest(job_config(job).model_dump(mode="json"))


def _held(folder: Path) -> dict:
    """A run folder's inputs.json ({} where it has none: a run made before it was written)."""
    path = folder / "inputs.json"
    return json.loads(path.read_text()) if path.is_file() else {}


def pending(all_jobs: list[Job], out: Path) -> list[Job]:
    """The jobs whose runs ``out`` does not hold yet. A finished run there must be the job's:
    its configuration (config.yaml) and, where it records them (inputs.json), its scene's
    files the same — else a LadfnError names the folder (a run of other settings, another
    scene or an older version of the loop is never taken for this one)."""
    import yaml

    from ladfn_sumo.errors import LadfnError
    from ladfn_sumo.experiments.provenance import config_digest

    todo, wrong, scenes = [], [], {}
    for job in all_jobs:
        folder = out / job.folder
        if not (folder / "metrics.json").is_file():
            todo.append(job)
            continue
        scene, config = job_inputs(job, scenes)
        held = _held(folder)
        made = yaml.safe_load((folder / "config.yaml").read_text()) if (folder / "config.yaml").is_file() else {}
        if config_digest(made or {}) != config or held.get("scene", scene) != scene:
            wrong.append(folder)
    if wrong:
        more = f", and {len(wrong) - 1} more" if len(wrong) > 1 else ""
        raise LadfnError(f"--out {out}: {wrong[0].relative_to(out)} holds a run of other settings, another scene or "
                         f"an older version of the loop (its config.yaml, inputs.json){more}; give another --out, "
                         "or remove those folders to run them again")
    return todo


def reuse(todo: list[Job], out: Path, base: Path) -> list[Job]:
    """Copy into ``out`` each run of ``todo`` that ``base`` holds with identical inputs — the
    same scene files, the same configuration as far as the run reads it (a Vanilla Stanley
    run does not read LADFN's planner keys) and the same clean commit — instead of running
    it; returns the jobs left to run. The copy's inputs.json names where it came from."""
    from ladfn_sumo.experiments.outputs import write_json
    from ladfn_sumo.experiments.provenance import DIRTY

    left, scenes = [], {}
    for job in todo:
        source = base / job.folder
        held = _held(source)
        same = bool(held) and (source / "metrics.json").is_file() and job.commit and \
            not job.commit.endswith(DIRTY) and held.get("commit") == job.commit and \
            (held.get("scene"), held.get("config")) == job_inputs(job, scenes)
        if not same:
            left.append(job)
            continue
        target = out / job.folder
        staging = target.parent / f".{target.name}.reused"
        shutil.rmtree(staging, ignore_errors=True)
        shutil.copytree(source, staging)
        write_json(staging / "inputs.json", {**held, "reused_from": str(source)})
        shutil.rmtree(target, ignore_errors=True)  # a folder without metrics.json: an unfinished run
        staging.rename(target)
    return left


def collect(all_jobs: list[Job], out: Path) -> list[dict]:
    rows = []
    for job in all_jobs:
        path = out / job.folder / "metrics.json"
        if path.is_file():
            m = json.loads(path.read_text())
            held = _held(out / job.folder)
            judged = {f"judge_{name}_{key}": figures[key] for name, figures in m.get("judges", {}).items()
                      for key in JUDGED}
            rows.append({**{k: m.get(k) for k in COLUMNS}, "label": job.label, "scene": job.scene,
                         "odometry": job.odometry, "commit": held.get("commit"),
                         "reused_from": held.get("reused_from"), **judged})
    return rows


def write_csv(rows: list[dict], path: Path) -> None:
    """A row a run: COLUMNS, then the judging estimators' figures where runs have them."""
    columns = COLUMNS + tuple(dict.fromkeys(k for row in rows for k in row if k.startswith("judge_")))
    with open(path, "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=columns)
        writer.writeheader()
        for row in rows:
            writer.writerow({k: row.get(k) for k in columns})


def judged_rows(rows: list[dict], judge: str) -> list[dict]:
    """The rows as judge ``judge`` measured their drives: its drift, yaw offset and APE in the
    drift columns (the drives themselves — how they ended, their distance — as they were; no
    after-start figures). Every summary of rows is then a summary of the judged drives."""
    out = []
    for row in rows:
        judged = {key: row.get(f"judge_{judge}_{key}", float("nan")) for key in JUDGED if key != "lost"}
        out.append({**row, **judged, "after_start_avg_drift_m": float("nan"),
                    "after_start_final_drift_m": float("nan")})
    return out


def judges(rows: list[dict]) -> list[str]:
    """The judging estimators the rows hold figures of, in order; not one that judged only its
    own drives (its figures are the drives' own)."""
    named = dict.fromkeys(k[len("judge_"):-len("_avg_drift_m")] for row in rows for k in row
                          if k.startswith("judge_") and k.endswith("_avg_drift_m"))
    return [judge for judge in named if any(row.get("odometry") != judge for row in rows
                                            if f"judge_{judge}_avg_drift_m" in row)]


def read_csv(path: Path) -> list[dict]:
    with open(path, newline="") as handle:
        rows = list(csv.DictReader(handle))
    for row in rows:
        for key in FLOATS:  # empty: not measured (an after-start figure of a run that ended in its start)
            row[key] = float(row[key]) if row.get(key) not in (None, "") else float("nan")
        row["seed"] = int(row["seed"])
        row["collision"] = str(row["collision"]).lower() == "true"
        row["filter"] = str(row["filter"]).lower() == "true"
        row["world_overlaps"] = int(row["world_overlaps"]) if row.get("world_overlaps") else None  # older files: none
        row["collided_with"] = row.get("collided_with") or None
        for key in [k for k in row if k.startswith("judge_")]:  # a judging estimator's figures (empty: none)
            value = row[key]
            row[key] = (str(value).lower() == "true") if key.endswith("_lost") else \
                (float(value) if value not in (None, "") else float("nan"))
    return rows


def summarise(rows: list[dict]) -> dict:
    """{(scene, label, range): {metric: (mean, std), "collisions": k, "departures": k, "runs": n}}."""
    groups: dict[tuple, list[dict]] = {}
    for row in rows:
        groups.setdefault((row["scene"], row["label"], float(row["lidar_range_m"])), []).append(row)
    summary = {}
    for key, members in groups.items():
        with warnings.catch_warnings():  # a metric no member has is nan, silently
            warnings.simplefilter("ignore", RuntimeWarning)
            cell = {m: (float(np.nanmean([r.get(m, np.nan) for r in members])),
                        float(np.nanstd([r.get(m, np.nan) for r in members]))) for m in METRICS}
        cell["collisions"] = sum(bool(r["collision"]) for r in members)
        cell["departures"] = sum(r.get("end_reason") == DEPARTURE for r in members)
        cell["runs"] = len(members)
        summary[key] = cell
    return summary


def ratios(summary: dict) -> dict:
    """{(scene, range, pair): {metric: Stanley mean / LADFN mean}} for the unfiltered and
    the filtered pair: how many times LADFN reduces Vanilla Stanley's drift."""
    out = {}
    for (scene, label, rng), cell in summary.items():
        if not label.startswith("LADFN"):
            continue
        base = summary.get((scene, label.replace("LADFN", "Vanilla Stanley"), rng))
        if base is None:
            continue
        pair = "+F" if label.endswith("+ F") else "no filter"
        out[(scene, rng, pair)] = {m: base[m][0] / max(cell[m][0], 1e-9) for m in ("avg_drift_m", "final_drift_m")}
    return out


def paired_log_ratios(rows: list[dict], metric: str = "avg_drift_m") -> dict[tuple, list[float]]:
    """{(scene, pair): [log(Stanley / LADFN) of each pair of runs on identical input]}:
    the same scene, LIDAR range, seed and odometry, one run each method (unfiltered with
    unfiltered, + F with + F). Only pairs in which both runs reached the goal: a run cut short
    by a collision or a road departure has drifted over a shorter road, and its drift says
    nothing against a whole run's (the tables count those runs beside the ratio, per method).
    Pairs with a value missing are left out too."""
    runs = {(r["scene"], r["label"], float(r["lidar_range_m"]), int(r["seed"]), r["odometry"]): r for r in rows}
    out: dict[tuple, list[float]] = {}
    for (scene, label, rng, seed, odometry), ladfn in sorted(runs.items()):
        if not label.startswith("LADFN"):
            continue
        base = runs.get((scene, label.replace("LADFN", "Vanilla Stanley"), rng, seed, odometry))
        values = (float(base.get(metric, np.nan)), float(ladfn.get(metric, np.nan))) if base else (np.nan, np.nan)
        if np.all(np.isfinite(values)) and base.get("end_reason") == GOAL and ladfn.get("end_reason") == GOAL:
            pair = "+F" if label.endswith("+ F") else "no filter"
            out.setdefault((scene, pair), []).append(float(np.log(max(values[0], 1e-9) / max(values[1], 1e-9))))
    return out


def bootstrap_ratio(units: list[list[float]], resamples: int = RESAMPLES, seed: int = 0) -> tuple[float, float, float]:
    """(ratio, low, high): the geometric mean of the paired ratios in ``units`` (lists of
    log ratios) and its 95 % percentile-bootstrap interval, resampling whole units with
    replacement (scipy.stats.bootstrap): a unit is a pair within a scene, or a scene of a
    family (its pairs are not independent of each other)."""
    from scipy.stats import bootstrap

    units = [np.asarray(u, dtype=float) for u in units if len(u)]
    if not units:
        return (float("nan"),) * 3
    estimate = float(np.exp(np.concatenate(units).mean()))
    if len(units) < 2:
        return estimate, float("nan"), float("nan")

    def statistic(index: np.ndarray) -> float:
        return float(np.concatenate([units[int(k)] for k in index]).mean())

    result = bootstrap((np.arange(len(units)),), statistic, vectorized=False, n_resamples=resamples,
                       method="percentile", random_state=np.random.default_rng(seed))
    return estimate, float(np.exp(result.confidence_interval.low)), float(np.exp(result.confidence_interval.high))


def by_estimator(rows: list[dict]) -> dict[str, list[dict]]:
    """The rows of each estimator (the ``odometry`` column), in the order they first appear."""
    out: dict[str, list[dict]] = {}
    for row in rows:
        out.setdefault(row["odometry"], []).append(row)
    return out


def estimators_markdown(rows: list[dict]) -> str:
    """The estimators side by side: over all scenes, each pair's paired ratios (units: scenes);
    beside each driving estimator, each estimator that judged its drives (the same pairs of
    drives, the drift the judge measured along them)."""
    judging = "; \"J judging E\": the drives on estimator E, their drift as judging estimator J measured it on " \
        "the same sweeps" if judges(rows) else ""
    lines = ["Paired ratios Stanley / LADFN over all scenes, each estimator (> 1: LADFN drifts less; 95 % bootstrap "
             "interval, resampling scenes) over the pairs in which both runs reached the goal, and Vanilla Stanley's "
             f"median final drift as % of the distance{judging}.", "",
             "| estimator | pair | pairs | avg drift | final drift | after-start final drift | Stanley final drift % "
             "(median) | departures Stanley / LADFN | collisions Stanley / LADFN |",
             "|---|---|---|---|---|---|---|---|---|"]
    for estimator, subset in by_estimator(rows).items():
        lines += _estimator_rows(estimator, subset)
        for judge in judges(subset):
            lines += _estimator_rows(f"{judge} judging {estimator}", judged_rows(subset, judge))
    return "\n".join(lines) + "\n"


def _estimator_rows(name: str, subset: list[dict]) -> list[str]:
    """The table rows of one estimator's figures, each pair."""
    by_metric = {m: paired_log_ratios(subset, m) for m in ("avg_drift_m", "final_drift_m", "after_start_final_drift_m")}
    out = []
    for pair, base_label in (("no filter", "Vanilla Stanley"), ("+F", "Vanilla Stanley + F")):
        keys = [k for k in by_metric["avg_drift_m"] if k[1] == pair]
        if not keys:
            continue
        cells = []
        for m in by_metric:
            ratio, low, high = bootstrap_ratio([by_metric[m].get(k, []) for k in keys])
            cells.append(f"{ratio:.2f}x [{low:.2f}, {high:.2f}]" if np.isfinite(low) else
                         f"{ratio:.2f}x" if np.isfinite(ratio) else "—")
        base = [100.0 * r["final_drift_m"] / r["distance_m"] for r in subset
                if r["label"] == base_label and r["distance_m"]]
        label = base_label.replace("Vanilla Stanley", "LADFN")
        pair_rows = [r for r in subset if r["label"] in (base_label, label)]
        departures = " / ".join(str(sum(r["label"] == who and r.get("end_reason") == DEPARTURE for r in pair_rows))
                                for who in (base_label, label))
        collisions = " / ".join(str(sum(r["label"] == who and bool(r["collision"]) for r in pair_rows))
                                for who in (base_label, label))
        count = sum(len(by_metric["avg_drift_m"][k]) for k in keys)
        median = f"{np.median(base):.2f}" if base else "—"
        out.append(f"| {name} | {pair} | {count} | " + " | ".join(cells)
                   + f" | {median} | {departures} | {collisions} |")
    return out


def paired_markdown(rows: list[dict]) -> str:
    """The paired ratios per scene (units: pairs) and over all scenes (units: scenes)."""
    lines = ["Paired ratios Stanley / LADFN on identical input (scene, range, seed), geometric mean over the pairs "
             "in which both runs reached the goal, with a 95 % bootstrap interval (per scene: resampling pairs; "
             "all scenes: resampling scenes).", "",
             "| scene | pair | pairs | avg drift | final drift | after-start final drift |",
             "|---|---|---|---|---|---|"]
    by_metric = {m: paired_log_ratios(rows, m) for m in ("avg_drift_m", "final_drift_m", "after_start_final_drift_m")}
    keys = sorted(by_metric["avg_drift_m"], key=lambda k: (k[1] == "+F", k[0]))  # unfiltered first

    def cell(units: list[list[float]]) -> str:
        ratio, low, high = bootstrap_ratio(units)
        if not np.isfinite(ratio):
            return "—"
        return f"{ratio:.2f}x [{low:.2f}, {high:.2f}]" if np.isfinite(low) else f"{ratio:.2f}x"

    for scene, pair in keys:
        values = [cell([[v] for v in by_metric[m].get((scene, pair), [])]) for m in by_metric]
        lines.append(f"| {scene} | {pair} | {len(by_metric['avg_drift_m'][(scene, pair)])} | "
                     + " | ".join(values) + " |")
    for pair in ("no filter", "+F"):
        scenes = [k for k in keys if k[1] == pair]
        if len(scenes) > 1:
            values = [cell([by_metric[m].get(k, []) for k in scenes]) for m in by_metric]
            count = sum(len(by_metric["avg_drift_m"][k]) for k in scenes)
            lines.append(f"| all {len(scenes)} scenes | {pair} | {count} | " + " | ".join(values) + " |")
    return "\n".join(lines) + "\n"


def summary_markdown(summary: dict, ratio: dict) -> str:
    lines = ["| scene | method | LIDAR range | avg drift [m] | final drift [m] | yaw offset [deg] "
             "| final drift after the start [m] | collisions | road departures |",
             "|---|---|---|---|---|---|---|---|---|"]
    for key in sorted(summary, key=lambda k: (k[0], list(METHODS).index(k[1]), k[2])):
        cell = summary[key]
        values = " | ".join(f"{cell[m][0]:.2f} ± {cell[m][1]:.2f}" if np.isfinite(cell[m][0]) else "—" for m in METRICS)
        lines.append(f"| {key[0]} | {key[1]} | {key[2]:g} m | {values} | {cell['collisions']}/{cell['runs']} | "
                     f"{cell['departures']}/{cell['runs']} |")
    lines += ["", "| scene | LIDAR range | pair | Stanley / LADFN avg drift | Stanley / LADFN final drift |",
              "|---|---|---|---|---|"]
    for (scene, rng, pair) in sorted(ratio):
        r = ratio[(scene, rng, pair)]
        lines.append(f"| {scene} | {rng:g} m | {pair} | {r['avg_drift_m']:.2f}x | {r['final_drift_m']:.2f}x |")
    return "\n".join(lines) + "\n"
