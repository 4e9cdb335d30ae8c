"""The regime map: where active navigation pays. A grid of cells — the feature side's facade
band, the traffic (none; vans beside the ego, away from the features; a van between the ego
and the features) and the estimator — each a family of scenes drawn from the written rules
(``scenes.rules``) with that one parameter moved, every method driven on each (the filtered
pair where there is traffic), 45 m, seed 0. The world is the rules' family (``rules``:
rich blocks and poor stretches with trees, alternating) or, as a test of the open-loop
closeness curve in the closed loop, a ``lone`` one (``Rules.lone``: one facade row along the
whole run, nothing else).

Scene ``k`` of every cell comes from ``default_rng([seed, k])``: the same road, lanes, bend
and blocks in every cell, only the facades' distance and the vans differ, so cells are
paired as well as their runs. The map's runs are shorter than the rules' (100-200 m instead
of 100-500 m): its compute budget. Per cell: Vanilla Stanley's final drift (% of the run,
median), the paired Stanley / LADFN ratios of average and final drift with 95 % bootstrap
intervals (resampling scenes) over the pairs in which both runs reached the goal, and each
method's departures and collisions beside them.
"""

from __future__ import annotations

import json
import shutil
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from ladfn_sumo.errors import LadfnError
from ladfn_sumo.experiments import sweep
from ladfn_sumo.scenes import rules as scene_rules

BANDS = ((14.0, 16.0), (18.0, 20.0), (22.0, 24.0), (26.0, 28.0))  # [m] below, at, around and past the cliff
TRAFFIC = {"none": {"dynamic": 0.0}, "beside": {"dynamic": 1.0, "vans_between": False},
           "between": {"dynamic": 1.0, "vans_between": True}}
RUN = (100.0, 150.0)  # [m] the map's runs (the rules say 100-500 m: the map's compute budget)
UNFILTERED = ("Vanilla Stanley", "LADFN")
WORLDS = {"rules": {}, "lone": {"lone": True}}


@dataclass(frozen=True)
class Cell:
    band: tuple[float, float]
    traffic: str
    run: tuple[float, float] = RUN
    world: str = "rules"

    @property
    def name(self) -> str:
        prefix = "" if self.world == "rules" else f"{self.world}_"  # the rules' cells keep their first names
        return f"{prefix}f{self.band[0]:g}-{self.band[1]:g}_{self.traffic}"

    @property
    def rules(self) -> scene_rules.Rules:
        return replace(scene_rules.RULES, rich_facade=self.band, run_length=self.run, **TRAFFIC[self.traffic],
                       **WORLDS[self.world])

    @property
    def methods(self) -> tuple[str, ...]:
        return UNFILTERED if self.traffic == "none" else tuple(sweep.METHODS)


def cells(bands=BANDS, traffic=tuple(TRAFFIC), run=RUN, worlds=("rules",)) -> list[Cell]:
    return [Cell(tuple(band), kind, tuple(run), world) for world in worlds for band in bands for kind in traffic]


def claim(out: Path, seed: int, run: tuple[float, float]) -> None:
    """``out`` holds one map's scenes and runs, named by cell and scene only: the family seed
    and the run lengths they were drawn with are written there first (``map.json``) and a
    second invocation with others is refused (a LadfnError), so no run of one map is taken
    for another's. More cells or scenes may be added to a map at any time."""
    identity = {"seed": int(seed), "run_m": [float(run[0]), float(run[1])]}
    path = out / "map.json"
    if path.is_file():
        held = json.loads(path.read_text())
        if held != identity:
            raise LadfnError(f"--out {out}: holds a map of family seed {held['seed']}, runs of "
                             f"{held['run_m'][0]:g}-{held['run_m'][1]:g} m; give another --out for seed {seed}, "
                             f"--run {run[0]:g}-{run[1]:g}")
        return
    out.mkdir(parents=True, exist_ok=True)
    staging = out / "map.json.partial"
    staging.write_text(json.dumps(identity) + "\n")
    staging.replace(path)


def write_cell(cell: Cell, seed: int, count: int, folder: Path, netconvert: str) -> dict[str, Path]:
    """The cell's scenes (``count`` of them, drawn by its rules) in ``folder``: name -> .sumocfg.
    A scene already written is kept (the map resumes); each is written in a staging folder
    and moved into place whole, so an interrupted map leaves no half-written scene."""
    out = {}
    for k in range(count):
        layout = scene_rules.draw(seed, k, cell.rules)
        final = folder / layout.name
        if not (final / f"{layout.name}.sumocfg").is_file():
            staging = folder / f".{layout.name}.partial"
            shutil.rmtree(staging, ignore_errors=True)
            shutil.rmtree(final, ignore_errors=True)
            scene_rules.write(layout, staging, netconvert, cell.rules)
            staging.rename(final)
        out[f"{cell.name}_{layout.name}"] = final / f"{layout.name}.sumocfg"
    return out


def jobs(cell: Cell, scenes: dict[str, Path], estimators, threads: int = 0, settings: str = "") -> list[sweep.Job]:
    """The cell's runs: each scene x estimator x the cell's methods, 45 m, seed 0 (on ``settings``)."""
    return [sweep.Job(str(cfg), name, label, 45.0, 0, estimator, threads, settings=settings)
            for name, cfg in scenes.items()
            for estimator in estimators for label in cell.methods]


def summarise(cell: Cell, rows: list[dict], estimator: str, judge: str = "") -> list[dict]:
    """The cell's figures for one estimator, a dict per pair (unfiltered; + F where there is
    traffic); with ``judge``, its drives as that judging estimator measured them."""
    rows = [r for r in rows if r["odometry"] == estimator and r["scene"].startswith(cell.name + "_")]
    if judge:
        rows, estimator = sweep.judged_rows(rows, judge), f"{judge} judging {estimator}"
    out = []
    for pair, (base, ladfn) in (("no filter", UNFILTERED), ("+F", ("Vanilla Stanley + F", "LADFN + F"))):
        if base not in cell.methods:
            continue
        pair_rows = [r for r in rows if r["label"] in (base, ladfn)]
        figures = {"world": cell.world, "band": f"{cell.band[0]:g}-{cell.band[1]:g}", "traffic": cell.traffic,
                   "estimator": estimator, "pair": pair, "scenes": len({r["scene"] for r in pair_rows})}
        stanley = [100.0 * r["final_drift_m"] / r["distance_m"] for r in pair_rows
                   if r["label"] == base and r["distance_m"]]
        figures["stanley_final_pct"] = float(np.median(stanley)) if stanley else float("nan")
        for metric, key in (("avg_drift_m", "avg"), ("final_drift_m", "final")):
            logs = sweep.paired_log_ratios(pair_rows, metric)
            ratio, low, high = sweep.bootstrap_ratio([v for (_, p), v in logs.items() if p == pair])
            figures.update({f"ratio_{key}": ratio, f"low_{key}": low, f"high_{key}": high})
        figures["pairs"] = sum(len(v) for (_, p), v in sweep.paired_log_ratios(pair_rows).items() if p == pair)
        for who, label in (("stanley", base), ("ladfn", ladfn)):
            own = [r for r in pair_rows if r["label"] == label]
            figures[f"departures_{who}"] = sum(r.get("end_reason") == sweep.DEPARTURE for r in own)
            figures[f"collisions_{who}"] = sum(bool(r["collision"]) for r in own)
        out.append(figures)
    return out


def markdown(table: list[dict]) -> str:
    lines = [("| world | facades [m] | traffic | estimator | pair | scenes | pairs both at the goal | Stanley final "
              "drift % (median) | Stanley / LADFN avg drift | final drift | departures Stanley / LADFN | collisions "
              "Stanley / LADFN |"), "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for c in table:
        cells_ = [_interval(c["ratio_avg"], c["low_avg"], c["high_avg"]), _interval(c["ratio_final"], c["low_final"],
                                                                                    c["high_final"])]
        lines.append(f"| {c['world']} | {c['band']} | {c['traffic']} | {c['estimator']} | {c['pair']} "
                     f"| {c['scenes']} | {c['pairs']} | {c['stanley_final_pct']:.2f} | " + " | ".join(cells_)
                     + f" | {c['departures_stanley']} / {c['departures_ladfn']} | {c['collisions_stanley']} / "
                     f"{c['collisions_ladfn']} |")
    return "\n".join(lines) + "\n"


def _interval(ratio: float, low: float, high: float) -> str:
    if not np.isfinite(ratio):
        return "—"
    text = f"{ratio:.2f}x [{low:.2f}, {high:.2f}]" if np.isfinite(low) else f"{ratio:.2f}x"
    return f"**{text}**" if np.isfinite(low) and low > 1.0 else text


def heatmap(path: Path, table: list[dict]) -> None:
    """The paired average-drift ratio per cell: rows the facade bands, columns traffic x
    estimator, one panel per pair; the interval written in each; a thick frame where the
    interval lies above 1 (LADFN drifts less with confidence)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import LogNorm

    pairs = [p for p in ("no filter", "+F") if any(c["pair"] == p for c in table)]
    bands = sorted({c["band"] for c in table}, key=lambda b: float(b.split("-")[0]))
    columns = sorted({(c["world"], c["traffic"], c["estimator"]) for c in table},
                     key=lambda k: (list(WORLDS).index(k[0]), list(TRAFFIC).index(k[1]), k[2]))
    fig, axes = plt.subplots(1, len(pairs), figsize=(2.2 * len(columns) * len(pairs) + 1, 1.0 * len(bands) + 1.8),
                             squeeze=False, layout="constrained")
    for ax, pair in zip(axes[0], pairs):
        grid = np.full((len(bands), len(columns)), np.nan)
        for c in table:
            if c["pair"] == pair:
                grid[bands.index(c["band"]), columns.index(_column(c))] = c["ratio_avg"]
        image = ax.imshow(grid, cmap="RdBu", norm=LogNorm(0.25, 4.0), aspect="auto")
        for c in table:
            if c["pair"] != pair:
                continue
            i, j = bands.index(c["band"]), columns.index(_column(c))
            text = f"{c['ratio_avg']:.2f}" if np.isfinite(c["ratio_avg"]) else "—"
            if np.isfinite(c["low_avg"]):
                text += f"\n[{c['low_avg']:.2f}, {c['high_avg']:.2f}]"
            text += f"\n{c['pairs']} of {c['scenes']} pairs"
            lost = (c["departures_stanley"] + c["collisions_stanley"], c["departures_ladfn"] + c["collisions_ladfn"])
            if any(lost):
                text += f"\nout S{lost[0]} L{lost[1]}"
            ax.text(j, i, text, ha="center", va="center", fontsize=7)
            if np.isfinite(c["low_avg"]) and c["low_avg"] > 1.0:
                ax.add_patch(plt.Rectangle((j - 0.48, i - 0.48), 0.96, 0.96, fill=False, lw=2.5, edgecolor="k"))
        ax.set_xticks(range(len(columns)), [("" if w == "rules" else f"{w}\n") + f"{t}\n{e}" for w, t, e in columns],
                      fontsize=7)
        ax.set_yticks(range(len(bands)), [f"{b} m" for b in bands], fontsize=8)
        ax.set_title(f"Stanley / LADFN average drift, {pair}", fontsize=9)
    fig.colorbar(image, ax=axes[0].tolist(), label="ratio (> 1: LADFN drifts less)")
    fig.savefig(path, dpi=130)
    plt.close(fig)


def _column(c: dict) -> tuple[str, str, str]:
    return c["world"], c["traffic"], c["estimator"]
