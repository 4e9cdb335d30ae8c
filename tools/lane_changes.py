#!/usr/bin/env python
"""The traffic's lane changes in a run, and what the estimate lost while each happened.

A van that changes lanes beside the ego moves its points across the sweeps: SUMO's default
lane change moves it a whole lane in one 0.1 s step, its continuous one over seconds
(``sumo.lane_change_duration``, SUMO's ``--lanechange.duration``). This reads SUMO's own
trajectory output of a run (its FCD: every vehicle's lane, position along it and lateral
offset each step) beside the run's trace.csv and prints each lane change of the traffic:
when, which vehicle, from and to which lane, the ego's lane, how far ahead of the ego (+) or
behind (-) along the lane, how long the vehicle moved sideways (0: in one step), and the xy
and yaw error the run's estimate made from the change's first sideways step to 3 s after it.

    # a run with SUMO's FCD written beside it; fcd.yaml:
    #   sumo: {extra_args: ["--fcd-output", "results/lc/fcd.xml", "--fcd-output.attributes", "lane,pos,posLat"]}
    python -m ladfn_sumo.run results/regime/scenes/f22-24_beside/g000/g000.sumocfg --method ladfn \\
        --config fcd.yaml --out results/lc/ladfn
    python tools/lane_changes.py results/lc/ladfn --fcd results/lc/fcd.xml

The run folder is a ``python -m ladfn_sumo.run --out`` folder (or a sweep's run folder): the
tool reads its trace.csv and metrics.json. The FCD must be of the same run (same scene, seed,
method and settings: the tool checks that the ego's path in it is the trace's).
"""

from __future__ import annotations

import argparse
import csv
import json
from pathlib import Path
from typing import NamedTuple

ROOT = Path(__file__).resolve().parent.parent

from ladfn_sumo.errors import fail

WINDOW = 3.0  # [s] after a lane change's first sideways step: the estimate's error made in it
SIDEWAYS = 0.05  # [m] off its lane's centre: the vehicle is moving between lanes
ATTRIBUTES = "lane,pos,posLat"  # the FCD's attributes the tool reads (SUMO writes posLat only when asked)


class Step(NamedTuple):
    lane: str  # SUMO lane id, edge_index
    lateral: float | None  # [m] offset from the lane's centre (SUMO's posLat)
    pos: float | None  # [m] along the lane (of the front bumper)


class Change(NamedTuple):
    t: float  # [s] the step the lane index changed
    vehicle: str
    lanes: tuple[str, str]
    ego_lane: str
    ahead: float  # [m] along the lane, the vehicle's front less the ego's (nan: on another edge)
    sideways: float  # [s] the vehicle moved sideways before and after the change
    start: float  # [s] its first sideways step (the change's step if it jumped)


def read_fcd(path: Path, ego: str) -> dict[float, dict[str, Step]]:
    """Every step's vehicles from SUMO's FCD output (sumolib reads it)."""
    import sumolib

    steps: dict[float, dict[str, Step]] = {}
    try:
        for step in sumolib.xml.parse(str(path), "timestep"):
            steps[round(float(step.time), 3)] = {v.id: Step(v.lane, _number(v.posLat), _number(v.pos))
                                                 for v in (step.vehicle or [])}
    except Exception as err:  # a file SUMO did not finish or not an FCD: one line
        fail(f"--fcd {path}: not a complete SUMO FCD output ({type(err).__name__}); "
             "give the --fcd-output file of a finished run")
    if not any(ego in vehicles for vehicles in steps.values()):
        fail(f"--fcd {path}: no vehicle {ego!r} in it; give the ego's id with --ego")
    for vehicles in steps.values():
        for vid, s in vehicles.items():
            if s.lane is None or s.pos is None or s.lateral is None:
                fail(f"--fcd {path}: vehicle {vid} has no lane, pos or posLat; write it with "
                     f"--fcd-output.attributes {ATTRIBUTES}")
    return steps


def _number(text: str | None) -> float | None:
    return None if text is None else float(text)


def lane_changes(steps: dict[float, dict[str, Step]], ego: str) -> list[Change]:
    times = sorted(steps)
    changes, last = [], {}
    for i, t in enumerate(times):
        for vid, s in steps[t].items():
            if vid != ego and vid in last and last[vid] != s.lane:
                first, end = _sideways(steps, times, vid, i, -1), _sideways(steps, times, vid, i, +1)
                e = steps[t].get(ego)
                same_edge = e is not None and e.lane.rsplit("_", 1)[0] == s.lane.rsplit("_", 1)[0]
                ahead = s.pos - e.pos if same_edge else float("nan")
                changes.append(Change(t, vid, (last[vid], s.lane), e.lane if e else "-", ahead,
                                      round(times[end] - times[first], 3), times[first]))
            last[vid] = s.lane
    return changes


def _sideways(steps, times, vid: str, i: int, direction: int) -> int:
    """From the change's step ``i``, the last step in ``direction`` of the vehicle's unbroken
    run off its lane's centre (``i`` itself when it jumped: no such step next to it)."""
    j = i
    while 0 <= j + direction < len(times) and vid in steps[times[j + direction]] \
            and abs(steps[times[j + direction]][vid].lateral) > SIDEWAYS:
        j += direction
    return j


def read_trace(run: Path) -> dict[float, tuple[float, float]]:
    path = run / "trace.csv"
    if not path.is_file():
        fail(f"{run}: no trace.csv; give a run's folder (python -m ladfn_sumo.run --out)")
    with open(path, newline="") as handle:
        return {round(float(r["t"]), 3): (float(r["xy_error_m"]), float(r["yaw_error_deg"]))
                for r in csv.DictReader(handle)}


def made(trace: dict[float, tuple[float, float]], start: float, end: float) -> tuple[float, float] | None:
    """The xy [m] and yaw [deg] error the estimate made from ``start`` to ``end``, both clipped to
    the run (None: the window lies outside it)."""
    ticks = sorted(trace)
    start, end = max(start, ticks[0]), min(end, ticks[-1])
    if end <= start:
        return None
    a = trace[[t for t in ticks if t <= start][-1]]
    b = trace[[t for t in ticks if t <= end][-1]]
    return b[0] - a[0], b[1] - a[1]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("run", type=Path, help="a run's folder (trace.csv, metrics.json)")
    parser.add_argument("--fcd", type=Path, required=True, help="SUMO's --fcd-output of the same run")
    parser.add_argument("--ego", default="ego", help="the ego's vehicle id in the routes (default: ego)")
    args = parser.parse_args()
    if not args.fcd.is_file():
        fail(f"--fcd {args.fcd}: no such file; write one with sumo: {{extra_args: [--fcd-output, FILE]}} in --config")
    trace = read_trace(args.run)
    steps = read_fcd(args.fcd, args.ego)
    metrics = json.loads((args.run / "metrics.json").read_text()) if (args.run / "metrics.json").is_file() else {}
    ego_ticks = [t for t, v in steps.items() if args.ego in v]
    if ego_ticks and abs(max(ego_ticks) - max(trace)) > 0.15:
        fail(f"--fcd {args.fcd}: its ego drives until {max(ego_ticks):.1f} s, the run's trace until "
             f"{max(trace):.1f} s; give the FCD of this run")
    print(f"{args.run}: {metrics.get('method', '?')}{' + F' if metrics.get('filter') else ''}, "
          f"{metrics.get('odometry', '?')}, avg drift {metrics.get('avg_drift_m', float('nan')):.3f} m, "
          f"final xy error {trace[max(trace)][0]:.3f} m")
    changes = lane_changes(steps, args.ego)
    if not changes:
        print("no lane changes of the traffic")
        return
    print(f"| t [s] | vehicle | lanes | ego's lane | ahead [m] | sideways for [s] | xy error made in {WINDOW:g} s [m] "
          f"| yaw error made [deg] |")
    print("|---|---|---|---|---|---|---|---|")
    for c in changes:
        m = made(trace, c.start - 0.1, c.start + WINDOW)
        xy, yaw = (f"{m[0]:+.3f}", f"{m[1]:+.3f}") if m else ("-", "-")
        print(f"| {c.t:.1f} | {c.vehicle} | {c.lanes[0]} -> {c.lanes[1]} | {c.ego_lane} | {c.ahead:+.1f} | "
              f"{c.sideways:.1f} | {xy} | {yaw} |")


if __name__ == "__main__":
    try:
        main()
    except BrokenPipeError:
        from ladfn_sumo.errors import broken_pipe

        broken_pipe()
