"""Run one closed-loop experiment and write its results folder.

examples:
  python -m ladfn_sumo.run scenarios/scene3.sumocfg
  python -m ladfn_sumo.run scenarios/scene3.sumocfg --method stanley --filter --out results/s3_stanley_f
  python -m ladfn_sumo.run scenarios/scene2.sumocfg --lidar-range 55 --odometry kiss --seed 2
  python -m ladfn_sumo.run my_road.sumocfg --config my_settings.yaml
  python -m ladfn_sumo.run scenarios/scene3.sumocfg --record recordings/scene3   # sweeps, IMU, truth

methods:
  stanley  Vanilla Stanley: the start lane's centre at the speed of the traffic within
           20 m (the cruise speed when none is near); perception-unaware.
  ladfn    the shipped PPO planner (paper §IV-B): waypoints towards feature-rich
           structure and away from traffic, through a cubic spline, tracked by Stanley
           (--policy greedy / keep-lane: the MDP's baselines choose them instead).
  --filter "+F": vehicle points dropped before odometry and features (they still occlude).
  Both drive on the odometry's estimate; collisions and road departure are judged on the truth.

the seed (--seed) controls SUMO's randomness (its --seed: drivers' imperfection, departures)
and the LIDAR's noise, dropout and azimuth phase. The world's geometry has its own seed
(world.seed in --config) and the planner is deterministic, so one seed is one run, exactly.

scenario parameters (<param key=... value=...> on the ego's <vehicle> in the routes):
  ladfn.ego         true on exactly one vehicle: the one the loop drives
  ladfn.run_length  metres to drive along the route to the goal
                    (default: the route's length from the start less run.goal_margin, 40 m)
  ladfn.speed       cruise speed when no traffic is near [m/s] (default 8)

The folder holds config.yaml (effective config), gt.tum and est.tum (evo reads them:
evo_ape tum gt.tum est.tum), metrics.json, trajectory.png, drift.png, map.ply (the
accumulated point cloud, placed with the estimated poses), timing.json and trace.csv
(a row a tick: true and estimated lateral offset, speed and commanded speed, yaw
rate, xy and yaw error, the share of returns on vehicles, the gap to traffic).
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from ladfn_sumo.errors import (
    LadfnError,
    broken_pipe,
    caused_by_interrupt,
    check_numbers,
    fail,
    held_signals,
    interrupted,
    interruptible,
)
from ladfn_sumo.odometry.names import ESTIMATORS, JUDGES, estimator_settings


def parse_args(argv: list[str] | None = None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(prog="python -m ladfn_sumo.run", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("scenario", type=Path, help="a SUMO .sumocfg whose routes mark the ego (ladfn.ego)")
    parser.add_argument("--method", choices=["stanley", "ladfn"], default=None, help="default: ladfn")
    parser.add_argument("--filter", action="store_true", default=None, help='drop vehicle points ("+F")')
    parser.add_argument("--lidar-range", type=float, default=None, metavar="M", help="default: 45 m")
    parser.add_argument("--odometry", choices=list(ESTIMATORS), default=None,
                        help="loam: the LOAM-style estimator fused with the car's IMU and wheel speeds (default); "
                             "loam-lidar: the paper's LIDAR-only LOAM; kiss: KISS-ICP, for comparison; "
                             "oracle: the true pose (no drift: the planner's own closed-loop behaviour)")
    parser.add_argument("--judge", nargs="+", choices=list(JUDGES), default=None, metavar="NAME",
                        help="estimators that register the same sweeps beside the driving one and never steer "
                             "(odometry.judges): each writes est_NAME.tum, its drift in metrics.json and trace.csv; "
                             f"one or more of {', '.join(JUDGES)}")
    parser.add_argument("--policy", choices=["ppo", "greedy", "keep-lane"], default=None,
                        help="who picks ladfn's waypoints: the PPO model (default), or the MDP's greedy "
                             "one-step lookahead or keep-lane baseline")
    parser.add_argument("--seed", type=int, default=None, help="SUMO's and the LIDAR's randomness (default: 0)")
    parser.add_argument("--config", type=Path, default=None, metavar="FILE.yaml",
                        help="settings that differ from the defaults")
    parser.add_argument("--out", type=Path, default=None, metavar="DIR", help="default: results/<scene>_<method>[_f]")
    parser.add_argument("--overwrite", action="store_true", help="replace a finished run already in --out")
    parser.add_argument("--record", type=Path, default=None, metavar="DIR",
                        help="also write the run's sweeps, IMU samples and true poses into DIR, a new folder: "
                             "KISS-ICP's PLY folder, the KITTI layout, TUM, a ROS 2 bag, a Rerun run.rrd")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    args = parser.parse_args(argv)
    check_numbers(args, seed=(">=", 0), lidar_range=(">", 0))
    return args


def overrides(args: argparse.Namespace) -> dict:
    chosen = {"run": {}, "lidar": {}, "odometry": {}, "planner": {}}
    if args.method is not None:
        chosen["run"]["method"] = args.method
    if args.filter:
        chosen["run"]["filter"] = True
    if args.seed is not None:
        chosen["run"]["seed"] = args.seed
    if args.lidar_range is not None:
        chosen["lidar"]["range"] = args.lidar_range
    if args.odometry is not None:
        chosen["odometry"] = estimator_settings(args.odometry)
    if args.judge is not None:
        chosen["odometry"]["judges"] = args.judge
    if args.policy is not None:
        chosen["planner"]["policy"] = args.policy
    return {k: v for k, v in chosen.items() if v}


def run(args: argparse.Namespace) -> dict:
    with held_signals():  # numpy's and scipy's imports, whole (errors.held_signals)
        from ladfn_sumo.experiments.outputs import check_out

    if args.out is not None:  # writable? first: the stages' imports alone take seconds
        check_out(args.out, overwrite=True)

    with held_signals():  # a Ctrl-C during torch's import is taken after it (errors.held_signals)
        from ladfn_sumo.config import dump_config, load_config
        from ladfn_sumo.simulation.scenario import load_scenario

    config = load_config(args.config, overrides(args))
    scenario = load_scenario(args.scenario)
    name = f"{scenario.name}_{config.run.method}{'_f' if config.run.filter else ''}"
    out = args.out or Path("results") / name
    check_out(out, args.overwrite)  # before anything is simulated
    if args.record is not None:
        from ladfn_sumo.recording import check_record, estimate_size, expected_seconds, view

        check_record(args.record)
        seconds = expected_seconds(scenario.run_length, scenario.cruise_speed)
        print(f"recording into {args.record}: about {estimate_size(config.lidar, seconds):.0f} MB "
              f"({seconds:.0f} s of sweeps at {config.lidar.rate:g} Hz)"
              + ("" if view.available() else "; no run.rrd without rerun-sdk: pip install 'ladfn_sumo[view]'"))

    with held_signals():  # and during open3d's, libsumo's, numba's
        from ladfn_sumo.experiments.provenance import run_inputs
        from ladfn_sumo.experiments.report import write_results
        from ladfn_sumo.loop import ClosedLoop

    loop = ClosedLoop(scenario, config, args.record)
    start = time.perf_counter()
    if args.quiet:
        result = loop.run()
    else:
        from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

        with Progress(TextColumn(f"[bold]{name}"), BarColumn(), TextColumn("{task.completed:.0f}/{task.total:.0f} m"),
                      TimeElapsedColumn()) as bar:
            task = bar.add_task(name, total=1.0)  # metres once the loop reports them
            result = loop.run(lambda done, total: bar.update(task, completed=done, total=total))
            bar.update(task, completed=bar.tasks[0].total)  # an early end (collision, timeout) fills it too
    result.timing["wall"] = time.perf_counter() - start
    write_results(out, result, dump_config(config), run_inputs(args.scenario, config.model_dump(mode="json")))
    m = result.metrics
    print(f"{out}: {m['end_reason']} after {m['distance_m']:.0f} m in {m['duration_s']:.1f} s simulated "
          f"({real_time(result):.2f}x real time over the loop's {m['ticks']} ticks)")
    if result.timing.get("compile", 0.0) > 0.0:
        print(f"  this first run compiled the loop's numba kernels ({result.timing['compile']:.0f} s, not counted "
              "above); later runs load them from their cache (make setup compiles them)")
    print(f"  average drift {m['avg_drift_m']:.3f} m, final drift {m['final_drift_m']:.3f} m, "
          f"final yaw offset {m['yaw_offset_deg']:.2f} deg, APE RMSE {m['ape_rmse_m']:.3f} m "
          f"({m['ape_xy_rmse_m']:.3f} m in xy)")
    for judge, j in m.get("judges", {}).items():
        print(f"  judged by {judge}: average drift {j['avg_drift_m']:.3f} m, final drift {j['final_drift_m']:.3f} m, "
              f"final yaw offset {j['yaw_offset_deg']:.2f} deg" + (" (it lost the motion)" if j["lost"] else ""))
    return m


def real_time(result) -> float:
    """Simulated seconds per wall second over the loop's ticks, less what numba spent
    compiling in them: the speed of the loop itself, the same on the first run and the tenth."""
    ticks = result.stage_ticks
    busy = float(ticks["tick"].sum() - ticks["compile"].sum()) if "compile" in ticks else float(ticks["tick"].sum())
    return result.metrics["duration_s"] / max(busy, 1e-9)


def main(argv: list[str] | None = None) -> None:
    interruptible()
    try:
        args = parse_args(argv)
        run(args)
    except LadfnError as err:
        fail(str(err))
    except BrokenPipeError:  # python -m ladfn_sumo.run ... | head -1
        broken_pipe()
    except BaseException as err:
        if not caused_by_interrupt(err):
            raise
        interrupted("the run was stopped; nothing was written and earlier results are as they were")


if __name__ == "__main__":
    main()
