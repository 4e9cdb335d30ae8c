"""Numbers in the README and docs/ generated from the published files (tools/reference).

A number in a page is written between markers that name where it comes from, and
``tools/render_docs.py`` writes it (``--check``: says which differ). Inline::

    <!--v:pair:paper:loam:+F-->1.22x [0.96, 1.54]<!--/v-->

and a block (a table, a line with its command)::

    <!--block:table:regime/summary.md-->
    | ... |
    <!--/block-->

A key is ``kind:arg:arg...``, optionally ``|spec`` (a format spec for its number, or
``ratio``: the ratio without its interval). Kinds, their arguments and what they give:

- ``pair:TARGET:ESTIMATOR:PAIR[:METRIC[:SCENE]]`` the paired Stanley / LADFN ratio of a
  sweep (``sweep.bootstrap_ratio``: over scenes, or over pairs within ``SCENE``); PAIR
  ``no filter`` or ``+F``; METRIC ``avg`` (default), ``final``, ``after`` (after the start);
  ESTIMATOR ``E/J``: estimator E's drives as judge J measured them.
- ``cell:TARGET:BAND:TRAFFIC:ESTIMATOR:PAIR[:FIELD]`` a regime map's cell (cells.csv);
  FIELD ``avg`` (default) and ``final`` as ratios with intervals, or any column.
- ``span:TARGET:FIELD:COL=VALUE,...`` the least and greatest FIELD over the cells matching.
- ``count:TARGET:ESTIMATOR:LABEL[:COL=VALUE]`` how many runs (``*``: any estimator, label).
- ``stanley:TARGET:ESTIMATOR:PAIR`` Vanilla Stanley's median final drift, % of the run.
- ``drift:TARGET:ESTIMATOR:LABEL`` the least and greatest final drift, % of the run, over
  the runs that reached the goal.
- ``run:TARGET:SCENE:LABEL:RANGE:SEED:ESTIMATOR:COLUMN`` one run's figure.
- ``closeness:DISTANCE:LANE:ESTIMATOR`` the open-loop drift, % of distance (mean over seeds).
- ``bench:ESTIMATOR`` the loop's real-time factor in bench_loop.txt.
- ``row:PATH:COLUMN:KEY;KEY...`` a table's cell in a published file: the row whose first
  cells are the keys, the column by its header (``|mean``: a "mean +- std" cell's mean).

Blocks: ``headline`` (the README's table); ``estimators:TARGET`` and
``paired:TARGET:ESTIMATOR`` (a sweep's tables, from its results.csv);
``cells:TARGET[:COL=VALUE,...]`` (a map's cells) and ``grid:TARGET[:COL=VALUE,...]`` (their
average-drift ratios, a row a band); ``table:PATH[:N]`` (the N-th Markdown table of a
published file, first by default); ``text:PATH`` (a published file whole, as a code block);
``config`` (every configuration key); ``made:TARGET`` (the commands that make a
folder, with a link to its manifest).
"""

from __future__ import annotations

import csv
import json
import re
from functools import lru_cache
from pathlib import Path

import numpy as np

from ladfn_sumo.experiments import published, sweep
from ladfn_sumo.odometry.names import ESTIMATORS

INLINE = re.compile(r"<!--v:(?P<key>[^>]*?)-->(?P<text>.*?)<!--/v-->", re.S)
BLOCK = re.compile(r"<!--block:(?P<key>[^>]*?)-->\n(?P<text>.*?)<!--/block-->", re.S)
PAGES = ("README.md", "docs/*.md")
PAIRS = {"no filter": ("Vanilla Stanley", "LADFN"), "+F": ("Vanilla Stanley + F", "LADFN + F")}
METRICS = {"avg": "avg_drift_m", "final": "final_drift_m", "after": "after_start_final_drift_m"}


class RenderError(ValueError):
    """A key that names nothing (a file, a cell, a run that is not there)."""


class Source:
    """The published files, read once each."""

    def __init__(self, reference: Path = published.REFERENCE) -> None:
        self.reference = Path(reference)

    @lru_cache(maxsize=None)
    def rows(self, target: str) -> tuple[dict, ...]:
        path = self.reference / target / "results.csv"
        if not path.is_file():
            raise RenderError(f"{path}: no such file")
        return tuple(sweep.read_csv(path))

    @lru_cache(maxsize=None)
    def cells(self, target: str) -> tuple[dict, ...]:
        return tuple(_csv(self.reference / target / "cells.csv"))

    def text(self, relative: str) -> str:
        path = self.reference / relative
        if not path.is_file():
            raise RenderError(f"{path}: no such file")
        return path.read_text()


def _csv(path: Path) -> list[dict]:
    if not path.is_file():
        raise RenderError(f"{path}: no such file")
    with open(path, newline="") as handle:
        return list(csv.DictReader(handle))


def _interval(ratio: float, low: float, high: float, spec: str) -> str:
    if not np.isfinite(ratio):
        return "—"
    if spec == "ratio" or not np.isfinite(low):
        return f"{ratio:.2f}x"
    return f"{ratio:.2f}x [{low:.2f}, {high:.2f}]"


def _number(value: float, spec: str, default: str = ".2f") -> str:
    return format(float(value), spec or default)


def _estimator(rows, estimator: str) -> list[dict]:
    return [r for r in rows if estimator in ("*", r["odometry"])]


def pair(source: Source, spec: str, target: str, estimator: str, kind: str, metric: str = "avg",
         scene: str = "") -> str:
    estimator, _, judge = estimator.partition("/")  # "E/J": E's drives as judge J measured them
    rows = _estimator(source.rows(target), estimator)
    rows = sweep.judged_rows(rows, judge) if judge else rows
    logs = sweep.paired_log_ratios(rows, METRICS[metric])
    if scene:
        units = [[v] for v in logs.get((scene, kind), [])]
    else:
        units = [v for (_, p), v in sorted(logs.items()) if p == kind]
    if not units:
        raise RenderError(f"pair {target} {estimator} {kind} {scene}: no pairs both at the goal")
    return _interval(*sweep.bootstrap_ratio(units), spec)


def _matching(source: Source, target: str, conditions: dict[str, str]) -> list[dict]:
    found = [c for c in source.cells(target) if all(c.get(k) == v for k, v in conditions.items())]
    if not found:
        raise RenderError(f"{target}/cells.csv: no cell with {conditions}")
    return found


def cell(source: Source, spec: str, target: str, band: str, traffic: str, estimator: str, kind: str,
         field: str = "avg") -> str:
    found = _matching(source, target, {"band": band, "traffic": traffic, "estimator": estimator, "pair": kind})[0]
    if field in ("avg", "final"):
        return _interval(*(float(found[f"{p}_{field}"]) for p in ("ratio", "low", "high")), spec)
    value = found[field]
    return value if re.fullmatch(r"-?\d+", value) and not spec else _number(value, spec)


def span(source: Source, spec: str, target: str, field: str, where: str = "") -> str:
    conditions = dict(item.split("=", 1) for item in where.split(",") if item)
    values = [float(c[field]) for c in _matching(source, target, conditions)]
    unit = "x" if field.startswith(("ratio", "low", "high")) else ""
    return f"{_number(min(values), spec)}–{_number(max(values), spec)}{unit}"


def count(source: Source, spec: str, target: str, estimator: str, label: str, where: str = "") -> str:
    rows = [r for r in _estimator(source.rows(target), estimator) if label in ("*", r["label"])]
    if where:
        column, value = where.split("=", 1)
        rows = [r for r in rows if str(r.get(column)) == value]
    return str(len(rows))


def _final_pct(rows) -> list[float]:
    return [100.0 * r["final_drift_m"] / r["distance_m"] for r in rows if r["distance_m"]]


def stanley(source: Source, spec: str, target: str, estimator: str, kind: str) -> str:
    rows = [r for r in _estimator(source.rows(target), estimator) if r["label"] == PAIRS[kind][0]]
    return _number(np.median(_final_pct(rows)), spec)


def drift(source: Source, spec: str, target: str, estimator: str, label: str) -> str:
    rows = [r for r in _estimator(source.rows(target), estimator)
            if label in ("*", r["label"]) and r["end_reason"] == sweep.GOAL]
    values = _final_pct(rows)
    return f"{_number(min(values), spec)}–{_number(max(values), spec)}"


def run(source: Source, spec: str, target: str, scene: str, label: str, lidar_range: str, seed: str,
        estimator: str, column: str) -> str:
    for r in source.rows(target):
        if (r["scene"], r["label"], float(r["lidar_range_m"]), int(r["seed"]), r["odometry"]) == \
                (scene, label, float(lidar_range), int(seed), estimator):
            return _number(r[column], spec, ".3f")
    raise RenderError(f"{target}/results.csv: no run {scene} {label} {lidar_range} m seed {seed} {estimator}")


def closeness(source: Source, spec: str, distance: str, lane: str, estimator: str) -> str:
    values = [float(r["drift_pct"]) for r in _csv(source.reference / "closeness" / "curve.csv")
              if float(r["distance_m"]) == float(distance) and r["lane"] == lane and r["estimator"] == estimator]
    if not values:
        raise RenderError(f"closeness/curve.csv: no drive at {distance} m, {lane}, {estimator}")
    return _number(np.mean(values), spec)


def bench(source: Source, spec: str, estimator: str) -> str:
    found = re.search(rf", {re.escape(estimator)}: .*?real-time factor ([0-9.]+)x",
                      source.text("bench_loop/bench_loop.txt"))
    if not found:
        raise RenderError(f"bench_loop/bench_loop.txt: no line for {estimator}")
    return _number(found.group(1), spec) + "x"


def row(source: Source, spec: str, relative: str, column: str, *keys: str) -> str:
    """The cell under header ``column`` of the first table row of a published file whose
    first cells are ``keys`` (separated by ``;``; the rest of the key, colons and all), as
    written there."""
    wanted = [k.strip() for k in ":".join(keys).split(";")]
    header = None
    for line in source.text(relative).splitlines():
        if not line.startswith("|"):
            header = None
            continue
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if header is None:
            header = cells
        elif cells[:len(wanted)] == wanted and column in header:
            found = cells[header.index(column)]
            return found.split(" +- ")[0] if spec == "mean" else found  # "mean": a "mean +- std" cell's mean
    raise RenderError(f"{relative}: no row {wanted} with a column {column!r}")


VALUES = {"pair": pair, "row": row, "cell": cell, "span": span, "count": count, "stanley": stanley, "drift": drift,
          "run": run, "closeness": closeness, "bench": bench}


def value(source: Source, key: str) -> str:
    key, _, spec = key.partition("|")
    kind, *args = key.split(":")
    if kind not in VALUES:
        raise RenderError(f"{kind!r}: no such kind of value (one of {', '.join(VALUES)})")
    try:
        return VALUES[kind](source, spec, *args)
    except TypeError as err:
        raise RenderError(f"{key}: wrong arguments ({err})") from None


NAMES = {"loam": "loam, with the car's IMU (the default)", "loam-lidar": "loam-lidar, the paper's LIDAR-only",
         "kiss": "KISS-ICP"}


def headline(source: Source, page: Path) -> str:
    """The README's table: the paper's scenes and family0, each driving estimator's paired
    ratios, then each judge's of the same drives."""
    lines = ["| scenes | drift measured by | Stanley / LADFN | Stanley + F / LADFN + F | LADFN's runs that failed |",
             "|---|---|---|---|---|"]
    for target, scenes in (("paper", "scenes 1-5"), ("family0", "family0 (20)")):
        driven = sweep.by_estimator(list(source.rows(target)))
        order = {name: k for k, name in enumerate(ESTIMATORS)}  # the default first; a name not known, last
        for estimator, rows in sorted(driven.items(), key=lambda item: order.get(item[0], len(order))):
            ladfn = [r for r in rows if r["label"].startswith("LADFN")]
            failed = f"{sum(r['end_reason'] != sweep.GOAL for r in ladfn)} of {len(ladfn)}"
            for judge in ["", *sweep.judges(rows)]:
                shown = sweep.judged_rows(rows, judge) if judge else rows
                ratios = [_pair_of(shown, kind) for kind in PAIRS]
                name = f"{NAMES.get(judge, judge)}, judging {estimator}'s drives" if judge else \
                    NAMES.get(estimator, estimator)
                lines.append(f"| {scenes} | {name} | " + " | ".join(ratios) + f" | {failed} |")
    return "\n".join(lines) + "\n"


def _pair_of(rows: list[dict], kind: str, metric: str = "avg") -> str:
    logs = sweep.paired_log_ratios(rows, METRICS[metric])
    return _interval(*sweep.bootstrap_ratio([v for (_, p), v in sorted(logs.items()) if p == kind]), "")


def table(source: Source, page: Path, relative: str, which: str = "1") -> str:
    tables = re.findall(r"(?m)((?:^\|.*\|[ \t]*\n)+)", source.text(relative))
    if len(tables) < int(which):
        raise RenderError(f"{relative}: has {len(tables)} tables, not {which}")
    return tables[int(which) - 1]


def text(source: Source, page: Path, relative: str) -> str:
    """A published text file whole, as a code block."""
    return "```\n" + source.text(relative).rstrip("\n") + "\n```\n"


def config(source: Source, page: Path) -> str:
    from ladfn_sumo.config import reference_markdown

    return reference_markdown()


def made(source: Source, page: Path, target: str) -> str:
    held = json.loads(source.text(f"{target}/{published.MANIFEST}"))
    link = Path("..") if page.parent.name == "docs" else Path(".")
    where = (link / "tools" / "reference" / target / published.MANIFEST).as_posix()
    commands = "; ".join(f"`{c}`" for c in held["commands"])
    if held.get("regenerated"):
        state = f"on commit `{held['commit'][:10]}`, {held['wall_s'] / 60:.0f} min"
    else:
        state = "stitched from " + ", ".join(f"`{p['commit'][:7]}`" for p in held["stitched"]) + ", not yet remade"
    return f"Made by {commands} ({state}; [manifest]({where})).\n"


def estimators(source: Source, page: Path, target: str) -> str:
    """A sweep's estimators side by side (``sweep.estimators_markdown``)."""
    return sweep.estimators_markdown(list(source.rows(target)))


def paired(source: Source, page: Path, target: str, estimator: str) -> str:
    """A sweep's paired ratios per scene and over all, one estimator (``sweep.paired_markdown``);
    ``E/J``: estimator E's drives as judge J measured them."""
    estimator, _, judge = estimator.partition("/")
    rows = _estimator(source.rows(target), estimator)
    return sweep.paired_markdown(sweep.judged_rows(rows, judge) if judge else rows)


INTEGERS = ("scenes", "pairs", "departures_stanley", "departures_ladfn", "collisions_stanley", "collisions_ladfn")


def cells(source: Source, page: Path, target: str, where: str = "") -> str:
    """A regime map's cells (``regime.markdown``), those matching ``COL=VALUE,...``."""
    from ladfn_sumo.experiments import regime

    conditions = dict(item.split("=", 1) for item in where.split(",") if item)
    table = [{k: (int(v) if k in INTEGERS else float(v) if k.startswith(("ratio", "low", "high", "stanley")) else v)
              for k, v in c.items()} for c in _matching(source, target, conditions)]
    return regime.markdown(table)


def grid(source: Source, page: Path, target: str, where: str = "") -> str:
    """A map's average-drift ratios as a grid: a row a facade band (unfiltered, then + F),
    a column a traffic kind and estimator; bold where the interval lies above 1."""
    conditions = dict(item.split("=", 1) for item in where.split(",") if item)
    found = _matching(source, target, conditions)
    columns = list(dict.fromkeys((c["traffic"], c["estimator"]) for c in found))
    bands = sorted(dict.fromkeys(c["band"] for c in found), key=lambda b: float(b.split("-")[0]))
    lines = ["| facades | " + " | ".join(f"{t}, {e}" for t, e in columns) + " |", "|---|" + "---|" * len(columns)]
    for kind, prefix in (("no filter", ""), ("+F", "+ F: ")):
        for band in bands:
            row = {(c["traffic"], c["estimator"]): c for c in found if c["band"] == band and c["pair"] == kind}
            if not row:
                continue
            texts = []
            for column in columns:
                c = row.get(column)
                if c is None:
                    texts.append("")
                    continue
                text = _interval(float(c["ratio_avg"]), float(c["low_avg"]), float(c["high_avg"]), "")
                texts.append(f"**{text}**" if float(c["low_avg"]) > 1.0 else text)
            lines.append(f"| {prefix}{band.replace('-', '–')} m | " + " | ".join(texts) + " |")
    return "\n".join(lines) + "\n"


BLOCKS = {"headline": headline, "grid": grid, "table": table, "text": text, "config": config, "made": made,
          "estimators": estimators, "paired": paired, "cells": cells}


def block(source: Source, key: str, page: Path) -> str:
    kind, *args = key.split(":")
    if kind not in BLOCKS:
        raise RenderError(f"{kind!r}: no such kind of block (one of {', '.join(BLOCKS)})")
    return BLOCKS[kind](source, page, *args)


def render(text: str, source: Source, page: Path) -> str:
    """``text`` with every marked number and block written from the published files."""
    text = BLOCK.sub(lambda m: f"<!--block:{m['key']}-->\n{block(source, m['key'], page)}<!--/block-->", text)
    return INLINE.sub(lambda m: f"<!--v:{m['key']}-->{value(source, m['key'])}<!--/v-->", text)


def stale(text: str, source: Source, page: Path) -> list[tuple[str, str, str]]:
    """(key, as written, as generated) of each marked number or block that differs."""
    out = []
    for m in BLOCK.finditer(text):
        expected = block(source, m["key"], page)
        if m["text"] != expected:
            out.append((m["key"], m["text"], expected))
    for m in INLINE.finditer(text):
        expected = value(source, m["key"])
        if m["text"] != expected:
            out.append((m["key"], m["text"], expected))
    return out


def pages(root: Path = published.ROOT) -> list[Path]:
    return [p for pattern in PAGES for p in sorted(root.glob(pattern))]
