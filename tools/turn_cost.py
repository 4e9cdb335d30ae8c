#!/usr/bin/env python
"""Where a sweep's heading error is made: near the car's turns or away from them.

Reads every run's trace.csv under a sweep folder (tools/reproduce_paper.py --out) and
splits the yaw error each run accumulates after the start ramp (metrics.START_S) into
the part made near turns (from 0.5 s before to 2 s after any tick whose true yaw rate
exceeds --rate) and the rest; the heading error is what turns position error into a
growing drift, and odometry never takes it back.

    python tools/turn_cost.py results/paper
    python tools/turn_cost.py results/family0 --rate 3
    python tools/turn_cost.py results/regime/runs --group '_(none|beside|between)_'   # by traffic kind
    python tools/turn_cost.py results/regime_lone/runs --group '_(f[0-9-]+)_' --arrival   # + when LADFN gets there

Prints a table: per scene, estimator and method (and per estimator and method over all
scenes), the mean over its runs of |yaw error made near turns| and |made elsewhere| [deg],
the share of the time near turns, and the mean |final yaw error| [deg]; the xy error [m]
grown while the car moves across the road and elsewhere, the share of the time moving
across, the same growth per second of each (pooled over the runs: where the car is,
closeness shows here, not in the totals, which depend on how long it spent there), and how
far it moved sideways in all against how far it ended from where it began (travel close to
net: one move to a side and a hold; travel well above net: weaving).

With --arrival, a second table pairs each Vanilla Stanley run with LADFN's on the same scene,
estimator, filter, range and seed and splits both at the moment LADFN is in its final lane
for good (from then on within SETTLED of where it ends sideways): the xy error each had
made by then (the start ramp, the start hold, the move) and how fast each grew it after,
per second — medians over the pairs in which both runs reached the goal (a run whose
estimate was lost grows metres a second and would be all a mean says): what the closed
loop gets of closeness once there, and what it paid to get there.
"""

from __future__ import annotations

import argparse
import json
import re
from collections import defaultdict
from pathlib import Path
from typing import NamedTuple

import numpy as np

ROOT = Path(__file__).resolve().parent.parent

from ladfn_sumo.errors import fail
from ladfn_sumo.experiments.sweep import GOAL
from ladfn_sumo.metrics import START_S

BEFORE, AFTER = 5, 20  # ticks of 0.1 s around a turning tick that count as near it
LATERAL, ACROSS = 0.3, 10  # [m/s] moving across the road above this true dY/dt; ticks around it that count
SETTLED = 0.5  # [m] in its final lane: within this of where the run ends sideways (true Y), to the end


class Split(NamedTuple):
    """One run's figures (all but the sideways travel after ``START_S``)."""

    near: float  # [deg] |yaw error made near turns|
    elsewhere: float  # [deg] |made elsewhere|
    near_share: float  # of the ticks near turns
    final: float  # [deg] |final yaw error|
    xy_across: float  # [m] xy error grown while the car moves across the road
    xy_elsewhere: float  # [m] grown elsewhere
    across_share: float  # of the ticks moving across
    seconds_across: float  # [s]
    seconds_elsewhere: float  # [s]
    travel: float  # [m] sideways in all, the whole run (the start ramp's moves too)
    net: float  # [m] |where it ended sideways from where it began|


def _trace(path: Path) -> np.ndarray:
    return np.atleast_1d(np.genfromtxt(path, delimiter=",", names=True))  # a one-tick run is one row


def split(trace: Path, rate: float) -> Split:
    data = _trace(trace)
    t, error, yaw_rate = data["t"], data["yaw_error_deg"], data["yaw_rate_deg_s"]
    near, across = np.zeros(len(t), dtype=bool), np.zeros(len(t), dtype=bool)
    for k in np.flatnonzero(np.abs(yaw_rate) > rate):
        near[max(0, k - BEFORE):k + AFTER + 1] = True
    sideways = np.abs(np.gradient(data["y_m"], t)) > LATERAL if len(t) > 1 else np.zeros(1, dtype=bool)
    for k in np.flatnonzero(sideways):  # a lane change (true Y in the route frame), not a bend
        across[max(0, k - ACROSS):k + ACROSS + 1] = True
    change, later = np.diff(error), t[1:] >= START_S
    grown = np.diff(data["xy_error_m"])  # signed: what the xy error grew by, tick to tick
    y = data["y_m"]
    travel, net = float(np.abs(np.diff(y)).sum()), abs(float(y[-1] - y[0]))
    if not later.any():
        return Split(0.0, 0.0, 0.0, abs(float(error[-1])), 0.0, 0.0, 0.0, 0.0, 0.0, travel, net)
    dt, turning, moving = np.diff(t), near[1:] & later, across[1:] & later
    cruising = ~across[1:] & later
    return Split(abs(float(change[turning].sum())), abs(float(change[~near[1:] & later].sum())),
                 float(near[1:][later].mean()), abs(float(error[-1])), float(grown[moving].sum()),
                 float(grown[cruising].sum()), float(across[1:][later].mean()), float(dt[moving].sum()),
                 float(dt[cruising].sum()), travel, net)


class Arrival(NamedTuple):
    """A Stanley / LADFN pair split where LADFN settles in its final lane (after ``START_S``)."""

    settled: float  # [s] from when LADFN stays within SETTLED of its final Y
    end: float  # [s] LADFN's run's end
    before_stanley: float  # [m] xy error by then
    before_ladfn: float
    rate_stanley: float  # [mm/s] xy error grown from then to the run's end, a second (nan: no time left)
    rate_ladfn: float


def arrival(stanley: Path, ladfn: Path) -> Arrival:
    s, lad = _trace(stanley), _trace(ladfn)
    away = np.flatnonzero(np.abs(lad["y_m"] - lad["y_m"][-1]) > SETTLED)
    settled = max(START_S, float(lad["t"][min(away[-1] + 1, len(lad) - 1)]) if len(away) else 0.0)
    before, rate = [], []
    for data in (s, lad):
        k = min(int(np.searchsorted(data["t"], settled - 1e-6)), len(data) - 1)
        seconds = float(data["t"][-1] - data["t"][k])
        before.append(float(data["xy_error_m"][k]))
        rate.append(1000 * float(data["xy_error_m"][-1] - data["xy_error_m"][k]) / seconds if seconds > 0 else np.nan)
    return Arrival(settled, float(lad["t"][-1]), *before, *rate)


def _reached(trace: Path) -> bool:
    return json.loads((trace.parent / "metrics.json").read_text()).get("end_reason") == GOAL


def arrival_table(sweep: Path, traces: list[Path], key) -> None:
    """The --arrival table: per group, estimator and pair, over the Stanley / LADFN pairs of ``traces``."""
    pairs = defaultdict(list)
    for trace in traces:
        scene, estimator, method = trace.relative_to(sweep).parts[:3]
        if method.startswith("stanley"):
            partner = sweep.joinpath(scene, estimator, method.replace("stanley", "ladfn"),
                                     *trace.relative_to(sweep).parts[3:])
            if partner.is_file() and _reached(trace) and _reached(partner):
                pairs[key(scene), estimator, method.endswith("_f")].append(arrival(trace, partner))
    print(f"\nFrom LADFN's arrival in its final lane (within {SETTLED:g} m of its final Y to the end, not before "
          f"{START_S:g} s), each Stanley / LADFN pair on the same input, both at the goal; medians over the pairs\n")
    print("| scene | estimator | pair | pairs | LADFN there from / run's end [s] | xy error by then, "
          "Stanley / LADFN [m] | grown per s after, Stanley / LADFN [mm/s] |")
    print("|---|---|---|---|---|---|---|")
    for (scene, estimator, filtered), values in sorted(pairs.items()):
        a = Arrival(*np.nanmedian(values, axis=0))
        print(f"| {scene} | {estimator} | {'+F' if filtered else 'no filter'} | {len(values)} "
              f"| {a.settled:.1f} / {a.end:.1f} | {a.before_stanley:.3f} / {a.before_ladfn:.3f} "
              f"| {a.rate_stanley:.2f} / {a.rate_ladfn:.2f} |")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("sweep", type=Path, help="a sweep's --out folder (its run folders hold trace.csv)")
    parser.add_argument("--rate", type=float, default=3.0, help="[deg/s] a tick turns above this true yaw rate")
    parser.add_argument("--group", default=None, metavar="REGEX",
                        help="group the scenes by the regex's first group, e.g. '_(none|beside|between)_' for a "
                             "regime map's traffic kinds (results/regime/runs)")
    parser.add_argument("--arrival", action="store_true",
                        help="also the Stanley / LADFN pairs split where LADFN settles in its final lane")
    args = parser.parse_args()
    traces = sorted(args.sweep.glob("*/*/*/r*/s*/trace.csv"))
    if not traces:
        fail(f"{args.sweep}: no run folders with trace.csv; give a tools/reproduce_paper.py --out folder")
    if args.rate <= 0:
        fail(f"--rate {args.rate:g}: give a positive yaw rate [deg/s]")
    try:
        group = re.compile(args.group) if args.group else None
    except re.error as err:
        fail(f"--group {args.group!r}: not a regular expression ({err})")

    def key(scene: str) -> str:
        found = group.search(scene) if group else None
        return (found.group(1) if found.groups() else found.group(0)) if found else scene

    runs = defaultdict(list)
    for trace in traces:
        scene, estimator, method = trace.relative_to(args.sweep).parts[:3]
        runs[key(scene), estimator, method].append(split(trace, args.rate))
    print(f"yaw error after {START_S:g} s, split at |yaw rate| > {args.rate:g} deg/s "
          f"(near: {BEFORE / 10:g} s before to {AFTER / 10:g} s after such a tick); xy error [m] grown while "
          f"moving across the road (true |dY/dt| > {LATERAL:g} m/s, +-{ACROSS / 10:g} s: lane changes) and elsewhere; "
          "means over the runs\n")
    print("| scene | estimator | method | runs | near turns [deg] | elsewhere [deg] | time near turns "
          "| final yaw error [deg] | xy error grown across [m] | elsewhere [m] | time across "
          "| grown per s across / elsewhere [mm/s] | sideways travel / net [m] |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    scenes = {scene for scene, _, _ in runs}
    for estimator, method in sorted({key[1:] for key in runs}) if len(scenes) > 1 else ():  # and over all scenes
        every = [v for key, values in runs.items() if key[1:] == (estimator, method) for v in values]
        runs[f"all {len(scenes)} {'groups' if group else 'scenes'}", estimator, method] = every
    for (scene, estimator, method), values in sorted(runs.items(), key=lambda item: (item[0][0].startswith("all "),
                                                                                      item[0])):
        m, pooled = Split(*np.mean(values, axis=0)), Split(*np.sum(values, axis=0))
        rates = " / ".join(f"{1000 * grown / seconds:.2f}" if seconds else "-" for grown, seconds in (
            (pooled.xy_across, pooled.seconds_across), (pooled.xy_elsewhere, pooled.seconds_elsewhere)))
        print(f"| {scene} | {estimator} | {method} | {len(values)} | {m.near:.3f} | {m.elsewhere:.3f} "
              f"| {100 * m.near_share:.0f} % | {m.final:.3f} | {m.xy_across:.4f} | {m.xy_elsewhere:.4f} "
              f"| {100 * m.across_share:.0f} % | {rates} | {m.travel:.1f} / {m.net:.1f} |")
    if args.arrival:
        arrival_table(args.sweep, traces, key)


if __name__ == "__main__":
    main()
