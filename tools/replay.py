#!/usr/bin/env python
"""Register a recording (``python -m ladfn_sumo.run ... --record DIR``) with any of this
project's estimators: a recording made once is the identical input for each of them (and,
through its KISS-ICP folder, KITTI layout and TUM ground truth, for anyone else's).

    python -m ladfn_sumo.run scenarios/scene3.sumocfg --record recordings/scene3
    python tools/replay.py recordings/scene3                         # loam, loam-lidar, kiss
    python tools/replay.py recordings/scene3 --estimators loam-lidar --filter --out results/replay

Prints each estimator's average and final drift [m and % of the distance] and final yaw
offset against the recording's true poses; with --out, writes OUT/<estimator>.tum (the
estimated sensor poses in the first sweep's frame, as the recording's gt.tum).
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

from ladfn_sumo.errors import fail, interrupted, interruptible
from ladfn_sumo.odometry.names import ESTIMATORS


def main(argv=None) -> None:
    interruptible()
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("recording", type=Path, help="a --record folder (it holds meta.json and sweeps/)")
    parser.add_argument("--estimators", nargs="+", choices=[e for e in ESTIMATORS if e != "oracle"],
                        default=["loam", "loam-lidar", "kiss"])
    parser.add_argument("--filter", action="store_true", help='"+F": drop the points labelled vehicle')
    parser.add_argument("--out", type=Path, default=None, help="write <estimator>.tum here")
    args = parser.parse_args(argv)
    if not (args.recording / "meta.json").is_file() or not (args.recording / "sweeps").is_dir():
        fail(f"{args.recording}: not a recording (no meta.json and sweeps/); make one with "
             "python -m ladfn_sumo.run SCENE --record DIR")
    if args.out is not None and args.out.exists() and not args.out.is_dir():
        fail(f"--out {args.out}: is a file; give a folder")

    from ladfn_sumo.experiments.outputs import tum_text, write_atomic
    from ladfn_sumo.metrics import drift_metrics
    from ladfn_sumo.recording.replay import replay

    print(f"{args.recording}{' +F' if args.filter else ''}:")
    meta = json.loads((args.recording / "meta.json").read_text())
    if "loam" in args.estimators:
        missing = [what for what, there in (("IMU samples", (args.recording / "imu.csv").is_file()),
                                            ("wheel speeds", (args.recording / "wheels.csv").is_file()
                                             and "axle_m" in (meta.get("wheels") or {}))) if not there]
        if missing:  # the graph takes what there is: the IMU alone, or nothing (the LIDAR-only loam)
            alone = "the LIDAR-only loam" if "IMU samples" in missing else "the LIDAR and the IMU's graph"
            print(f"  (the recording has no {' and no '.join(missing)}: loam is {alone} here)")
    try:
        for name in args.estimators:
            start = time.perf_counter()
            times, poses, truth = replay(args.recording, name, args.filter)
            m = drift_metrics(truth, poses)
            share = 100.0 / max(m.distance_m, 1e-9)
            print(f"  {name:10s} average drift {m.avg_drift_m:.3f} m ({m.avg_drift_m * share:.2f} %), final "
                  f"{m.final_drift_m:.3f} m ({m.final_drift_m * share:.2f} %), yaw offset {m.yaw_offset_deg:.2f} deg "
                  f"over {m.distance_m:.0f} m, {len(times)} sweeps in {time.perf_counter() - start:.0f} s")
            if args.out is not None:
                write_atomic(args.out / f"{name.replace('+', '_')}.tum", tum_text(times, poses))
    except KeyboardInterrupt:
        interrupted("the replay was stopped; the estimators finished so far are written")


if __name__ == "__main__":
    main()
