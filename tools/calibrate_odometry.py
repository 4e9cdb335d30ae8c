#!/usr/bin/env python
"""Odometry calibration: drift per estimator on purpose-built stretches, every estimator
registering the identical recorded sweeps.

The ego drives open loop (no estimate feeds back) from rest to 8 m/s in 2 s, then at
constant speed, along a fixed lateral line for 150 m of ``scenarios/calibration``:

  (a) rich:    buildings with detailed facades on the left, 18-20 m from the road centre
               (a wide street: parking and sidewalk before them), lamps at 7.6 m; lane
               centre (Y = 0)
  (b) hug:     the same stretch, hugging the feature side (left lane, Y = +3.5 m)
  (c) poor:    ground and sparse trees only, lane centre
  (d) traffic: the rich stretch with two vans within 10 m (left lane just ahead, own
               lane ahead), starting and driving with the ego, unfiltered
  (e) traffic + F: the same, vehicle points filtered out ("+F")
  (d', e')     the same two vans on the poor stretch, unfiltered and filtered
  (a*, b*)     as (a, b) with the facades 8 m closer (10-12 m from the road centre)
  (h, i)       far: the rich stretch's buildings 5 m further out (facades 23-25 m) and
               nothing nearer (no lamps), lane centre and hugging the feature side
  (f, g)       the rich stretch with a lane change to the left 40 m in, 3.5 m sideways
               over 30 m (yaw rate up to 9 deg/s) or over 15 m (up to 35 deg/s, what the
               closed loop's planner asks at worst): does rotation cost the estimator?
  (j)          bare: the road, its sidewalks and curbs and the ground beside, nothing
               else (no buildings, trees, poles, no procedural dressing): what the sweeps
               of an OpenStreetMap arm past the last building see (the junction
               benchmark's j002); lane centre
  (k)          bare with a bend: 50 m straight, then 90 deg to the left at 60 m radius
               (7.6 deg/s, 1.1 m/s^2 at 8 m/s), lane centre
  (l)          the rich stretch starting among eight parked vans (four each side, nose to
               tail, from 9 m behind the ego's front to 21 m ahead), filtered (+F): the
               start among filtered vans of scene 3 + F and family0's g007 + F

Each stretch and seed is driven once; its sweeps are kept and registered by every
estimator in the same process, so all see the same input and the same machine load.
Columns: drift = final xy error / distance, z = final height error / distance (both %,
mean +- std over seeds), ramp = xy error at the end of the 2 s start ramp [m], and the
registration time per sweep (median and p90 over all sweeps) [ms].

    python tools/calibrate_odometry.py [--seeds 3] [--jobs 2] [--backends loam-lidar kiss]
    python tools/calibrate_odometry.py --backends loam-lidar --variant last-sweep:motion_window=1 --seeds 1
    python tools/calibrate_odometry.py --backends loam-lidar --ramp 0 --seeds 1          # start at speed
    python tools/calibrate_odometry.py --backends kiss --variant kiss-double:kiss.sparse=false   # KISS-ICP two ways

Probes of what an estimator's drift comes from, on the same stretches: ``--drop LABEL...``
takes those returns out of every sweep before any estimator sees it (``--drop ground road
sidewalk``: no ground rings), ``--lidar KEY=VALUE,...`` drives another sensor
(``--lidar channels=64,points_per_second=1200000``: a 64-beam one; ``noise_std=0``).
"""

from __future__ import annotations

import argparse
import csv
import io
import os
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import replace
from pathlib import Path
from typing import NamedTuple

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parent.parent

from ladfn_sumo.errors import check_numbers, fail
from ladfn_sumo.odometry.names import ESTIMATORS
from ladfn_sumo.world.labels import Label


class Stretch(NamedTuple):
    scene: str  # scenarios/calibration/<scene>.sumocfg
    lateral: float  # [m] the line driven, left positive
    filtered: bool  # vehicle points out (+F)
    shifts: tuple[tuple[float, float, float], ...] = ()  # lane changes (ScriptedEgo.shifts)
    bare: bool = False  # the world without its procedural dressing


STRETCHES = {
    "(a) rich, lane centre": Stretch("rich", 0.0, False),
    "(b) rich, hugging the feature side": Stretch("rich", 3.5, False),
    "(c) poor: ground, sparse trees": Stretch("poor", 0.0, False),
    "(d) rich + two vans within 10 m, unfiltered": Stretch("traffic_rich", 0.0, False),
    "(e) rich + two vans within 10 m, filtered (+F)": Stretch("traffic_rich", 0.0, True),
    "(d') poor + two vans within 10 m, unfiltered": Stretch("traffic_poor", 0.0, False),
    "(e') poor + two vans within 10 m, filtered (+F)": Stretch("traffic_poor", 0.0, True),
    "(a*) rich, facades 8 m closer, lane centre": Stretch("rich_near", 0.0, False),
    "(b*) the same, hugging the feature side": Stretch("rich_near", 3.5, False),
    "(h) far: facades 23-25 m, nothing nearer, lane centre": Stretch("far", 0.0, False),
    "(i) the same, hugging the feature side": Stretch("far", 3.5, False),
    "(f) rich, a lane change over 30 m": Stretch("rich", 0.0, False, ((40.0, 3.5, 30.0),)),
    "(g) rich, a lane change over 15 m": Stretch("rich", 0.0, False, ((40.0, 3.5, 15.0),)),
    "(j) bare: road, curbs and ground only, lane centre": Stretch("bare", 0.0, False, (), bare=True),
    "(k) bare, a 90 deg bend of 60 m radius": Stretch("bare_bend", 0.0, False, (), bare=True),
    "(l) rich, starting among eight parked vans, filtered (+F)": Stretch("parked_rich", 0.0, True),
}
CODES = {name[1:name.index(")")]: name for name in STRETCHES}  # "a" -> "(a) rich, lane centre"
COLUMNS = ("drift_pct", "z_pct", "ramp_error_m")


def estimators(backends: list[str], variants: list[str]) -> dict[str, dict]:
    """Name -> OdometryConfig fields: the estimators named (``odometry.base.ESTIMATORS``),
    then each variant ``name:key=value,key=value`` of the paper's LIDAR-only loam, or of
    KISS-ICP where its keys are ``kiss.KEY`` (checked here, before any drive)."""
    from ladfn_sumo.odometry.base import OdometryConfig, estimator_settings

    out = {name: estimator_settings(name) for name in backends}
    for spec in variants:
        name, _, pairs = spec.partition(":")
        values = _pairs("--variant", spec, pairs if name else "",
                        "NAME:key=value[,key=value], e.g. last-sweep:motion_window=1")
        if all(key.startswith("kiss.") for key in values):
            settings = {**estimator_settings("kiss"), "kiss": {key[5:]: value for key, value in values.items()}}
        else:
            settings = estimator_settings("loam-lidar", loam=values)
        out[name] = _checked("--variant", spec, OdometryConfig, settings)
    return out


def lidar_settings(spec: str) -> dict:
    """``--lidar key=value,...`` as the lidar section's fields, checked before any drive."""
    from ladfn_sumo.sensor.lidar import LidarConfig

    values = _pairs("--lidar", spec, spec, "KEY=VALUE[,KEY=VALUE], e.g. channels=64", empty=True)
    return _checked("--lidar", spec, LidarConfig, values)


def _pairs(flag: str, spec: str, pairs: str, expected: str, empty: bool = False) -> dict:
    """``key=value,key=value`` as a dict of YAML values (none: only if ``empty``); a malformed
    one: one line naming ``flag``."""
    items = [item.split("=", 1) for item in pairs.split(",")] if pairs else []
    if (not items and not empty) or any(len(item) != 2 for item in items):
        fail(f"{flag} {spec!r}: expected {expected}")
    return {key: yaml.safe_load(value) for key, value in items}


def _checked(flag: str, spec: str, model, settings: dict) -> dict:
    """``settings`` if ``model`` takes them, else one line naming ``flag`` and the first bad key."""
    from pydantic import ValidationError

    try:
        model(**settings)
    except ValidationError as err:
        first = err.errors()[0]
        fail(f"{flag} {spec!r}: {'.'.join(map(str, first['loc']))}: {first['msg']}")
    return settings


def one_drive(job: tuple) -> list[tuple[str, str, int, dict, np.ndarray]]:
    """Record one stretch and seed, register it with every estimator (``threads``: this
    worker's share of the cores; ``ride``: the sprung body, the IMU and the wheel speeds, or the flat car;
    ``lidar``: the sensor's settings; ``drop``: labels whose returns no estimator gets)."""
    from ladfn_sumo.experiments.calibration import record_open_loop, replay
    from ladfn_sumo.odometry.base import OdometryConfig
    from ladfn_sumo.sensor.body import BodyConfig
    from ladfn_sumo.sensor.imu import ImuConfig
    from ladfn_sumo.sensor.lidar import LidarConfig
    from ladfn_sumo.sensor.wheels import WheelConfig
    from ladfn_sumo.world.static import WorldConfig
    from ladfn_sumo.world.world import CastingConfig

    stretch, seed, named, ramp, threads, ride, lidar, drop = job
    scene, lateral, filtered, shifts, bare = STRETCHES[stretch]
    recording = record_open_loop(ROOT / "scenarios" / "calibration" / f"{scene}.sumocfg", lateral=lateral,
                                 filter_vehicles=filtered, seed=seed, ramp=ramp, casting=CastingConfig(threads=threads),
                                 shifts=shifts, body=BodyConfig(enabled=ride), imu=ImuConfig(enabled=ride),
                                 wheels=WheelConfig(enabled=ride), lidar=LidarConfig(**lidar),
                                 world=WorldConfig(dressing="never") if bare else None)
    if drop:
        recording = replace(recording, scans=tuple(scan.select(~np.isin(scan.label, drop)) for scan in recording.scans))
    rows = []
    for name, settings in named.items():
        run = replay(recording, OdometryConfig(**{**settings, "threads": threads}))
        rows.append((name, stretch, seed, run.summary(), 1000.0 * run.seconds))
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--jobs", type=int, default=2, help="worker processes (one SUMO each)")
    parser.add_argument("--backends", nargs="+", default=["loam", "loam-lidar", "kiss"],
                        choices=list(ESTIMATORS), help="loam: one factor graph of the LIDAR, the IMU and the wheel "
                        "speeds (odometry/fusion.py); loam-lidar: the paper's LIDAR-only; kiss: KISS-ICP")
    parser.add_argument("--variant", action="append", default=[], metavar="NAME:KEY=VALUE,...",
                        help="a variant of the paper's LIDAR-only loam registering the same sweeps, "
                        "e.g. last-sweep:motion_window=1")
    parser.add_argument("--ride", choices=["body", "flat"], default="body",
                        help="body: the sensors on the sprung body (ISO 8608 class A road) with the IMU (default); "
                        "flat: the car on a perfect plane, no IMU (the calibration before the body)")
    parser.add_argument("--ramp", type=float, default=2.0, help="[s] from rest to speed; 0: at speed from the start")
    parser.add_argument("--stretches", nargs="+", default=list(STRETCHES), choices=[*STRETCHES, *CODES],
                        metavar="NAME", help="stretches by name or by their letter: a c h (default: all)")
    parser.add_argument("--drop", nargs="+", default=[], choices=[label.name.lower() for label in Label][1:],
                        metavar="LABEL", help="take these returns out of every sweep before any estimator sees it "
                        "(a probe: e.g. ground road sidewalk)")
    parser.add_argument("--lidar", default="", metavar="KEY=VALUE,...",
                        help="the sensor's settings (lidar section), e.g. channels=64,points_per_second=1200000")
    parser.add_argument("--out", type=Path, default=None, metavar="DIR",
                        help="also write DIR/drives.csv (a row a drive and estimator) and DIR/summary.md (the table)")
    args = parser.parse_args()
    args.stretches = [CODES.get(name, name) for name in args.stretches]
    if args.out is not None and args.out.exists() and not args.out.is_dir():
        fail(f"--out {args.out}: is a file; give a folder")
    check_numbers(args, seeds=(">=", 1), jobs=(">=", 1), ramp=(">=", 0))
    named = estimators(args.backends, args.variant)
    lidar = lidar_settings(args.lidar)
    drop = [int(Label[name.upper()]) for name in args.drop]
    share = max(1, (os.cpu_count() or 1) // args.jobs)
    jobs = [(stretch, seed, named, args.ramp, share, args.ride == "body", lidar, drop) for stretch in args.stretches
            for seed in range(args.seeds)]
    start = time.perf_counter()
    with ProcessPoolExecutor(args.jobs) as pool:
        results = [row for rows in pool.map(one_drive, jobs) for row in rows]
    text = summary(results, named, args)
    print(text.replace("\n\n|", f" ({args.jobs} jobs, {time.perf_counter() - start:.0f} s wall)\n\n|", 1))
    if args.out is not None:
        write_out(args.out, results, text)


def summary(results: list, named: dict, args) -> str:
    """The table: a row a stretch, for each estimator drift and z (mean +- std over the
    seeds), the ramp's error and the registration's median / p90 ms; then the time a sweep."""
    lines = [f"drift and z [% of distance], mean +- std over {args.seeds} seeds; ramp: xy error [m] at the end of the "
             f"{args.ramp:g} s start; registration ms a sweep, median / p90", ""]
    probes = ([f"without the returns of {', '.join(args.drop)}"] if args.drop else []) + \
        ([f"the sensor with {args.lidar}"] if args.lidar else [])
    if probes:
        lines[0] += f" ({'; '.join(probes)})"
    # an estimator with a covariance (loam) also: the share of sweeps whose motion's NEES is inside its 95 % bound
    consistent = {n for n in named if all("nees_inside_pct" in r[3] for r in results if r[0] == n)}
    header = " | ".join(f"{n} drift % | {n} z % | {n} ramp m | {n} ms" + (f" | {n} NEES in 95 %" if n in consistent
                                                                          else "") for n in named)
    lines.append(f"| stretch | {header} |\n|---|" + "".join("---|" * (5 if n in consistent else 4) for n in named))
    for stretch in args.stretches:
        cells = []
        for name in named:
            rows = [r for r in results if r[0] == name and r[1] == stretch]
            for column in COLUMNS:
                values = np.array([r[3][column] for r in rows])
                cells.append(f"{values.mean():.2f} +- {values.std():.2f}" if column != "ramp_error_m"
                             else f"{values.mean():.2f}")
            ms = np.concatenate([r[4] for r in rows])
            cells.append(f"{np.median(ms):.0f} / {np.percentile(ms, 90):.0f}")
            if name in consistent:
                cells.append(f"{np.mean([r[3]['nees_inside_pct'] for r in rows]):.0f}")
        lines.append(f"| {stretch} | " + " | ".join(cells) + " |")
    lines += ["", "registration time over every sweep of every stretch [ms]:"]
    base = np.concatenate([r[4] for r in results if r[0] == next(iter(named))])
    for name in named:
        ms = np.concatenate([r[4] for r in results if r[0] == name])
        lines.append(f"  {name}: median {np.median(ms):.1f}, p90 {np.percentile(ms, 90):.1f}, mean {ms.mean():.1f}, "
                     f"max {ms.max():.0f}; mean {ms.mean() / base.mean():.2f}x {next(iter(named))}'s")
    return "\n".join(lines) + "\n"


def write_out(out: Path, results: list, text: str) -> None:
    """OUT/drives.csv (a row a stretch, seed and estimator, full precision) and OUT/summary.md
    (the table), each written whole."""
    from ladfn_sumo.experiments.outputs import write_atomic

    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    nees = any("nees_inside_pct" in r[3] for r in results)  # a column where an estimator has a covariance
    writer.writerow(["stretch", "seed", "estimator", *COLUMNS, "ms_median", "ms_p90", *(["nees_inside_pct"] * nees)])
    for name, stretch, seed, figures, ms in results:
        writer.writerow([stretch, seed, name, *(repr(float(figures[c])) for c in COLUMNS),
                         f"{np.median(ms):.2f}", f"{np.percentile(ms, 90):.2f}",
                         *([repr(float(figures.get("nees_inside_pct", float("nan"))))] * nees)])
    write_atomic(out / "drives.csv", buffer.getvalue())
    write_atomic(out / "summary.md", text)

if __name__ == "__main__":
    main()
