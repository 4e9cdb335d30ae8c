#!/usr/bin/env python
"""Benchmark the LIDAR on scene 3 with its traffic: ms per sweep split into vehicle
update, static casting (the Embree BVH), vehicle boxes and packaging (ray directions,
rolling-shutter poses, noise, the Scan), and sweeps per second, for each casting engine.

    python tools/bench_lidar.py [--sweeps 100] [--scenario scenarios/scene3.sumocfg]

Medians over sweeps; the machine is noisy, so compare the ratios, not the absolute ms.
"""

from __future__ import annotations

import argparse
import time
from collections import defaultdict
from pathlib import Path

import numpy as np

from ladfn_sumo.cosim import CoSimulation
from ladfn_sumo.errors import check_numbers
from ladfn_sumo.simulation.scenario import load_scenario
from ladfn_sumo.simulation.scripted import ScriptedEgo
from ladfn_sumo.world import world as world_module
from ladfn_sumo.world.world import CastingConfig

ROOT = Path(__file__).resolve().parent.parent


class Stopwatch:
    def __init__(self) -> None:
        self.samples: dict[str, list[float]] = defaultdict(list)

    def wrap(self, name: str, fn):
        def timed(*args, **kwargs):
            start = time.perf_counter()
            out = fn(*args, **kwargs)
            self.samples[name].append(time.perf_counter() - start)
            return out
        return timed

    def median_ms(self, name: str) -> float:
        return 1000.0 * float(np.median(self.samples[name]))


def bench(scenario_path: Path, engine: str, threads: int, sweeps: int) -> dict[str, float]:
    scenario = load_scenario(scenario_path)
    watch = Stopwatch()
    with CoSimulation(scenario, seed=0, casting=CastingConfig(engine=engine, threads=threads)) as sim:
        box = sim.start()
        s0, lateral = sim.frame.to_frenet(np.array([[box.x, box.y]]))[0]
        ego = ScriptedEgo(sim.frame, s0, lateral, scenario.cruise_speed)
        world, lidar = sim.world, sim.lidar
        world.set_vehicles = watch.wrap("vehicle update", world.set_vehicles)
        world._caster.cast = watch.wrap("static cast", world._caster.cast)
        original_boxes = world_module._finish_hits
        world_module._finish_hits = watch.wrap("vehicle boxes", original_boxes)
        lidar.scan = watch.wrap("sweep", lidar.scan)
        points = []
        try:
            for k in range(1, sweeps + 1):
                points.append(len(sim.tick(ego.pose(0.1 * k)).scan))
        finally:
            world_module._finish_hits = original_boxes
    sweep = watch.median_ms("sweep")
    cast = watch.median_ms("static cast") + watch.median_ms("vehicle boxes")
    return {
        "vehicle update": watch.median_ms("vehicle update"),
        "static cast": watch.median_ms("static cast"),
        "vehicle boxes": watch.median_ms("vehicle boxes"),
        "packaging": sweep - cast,
        "sweep": sweep,
        "points": float(np.median(points)),
        "triangles": float(len(sim.static.faces)),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--scenario", type=Path, default=ROOT / "scenarios" / "scene3.sumocfg")
    parser.add_argument("--sweeps", type=int, default=100)
    args = parser.parse_args()
    check_numbers(args, sweeps=(">=", 1))
    rows = [("open3d", 1), ("open3d", 0), ("embree", 1)]
    results = {row: bench(args.scenario, *row, args.sweeps) for row in rows}
    first = next(iter(results.values()))
    print(f"{args.scenario.name}: {first['triangles']:.0f} static triangles, "
          f"30 000 rays a sweep, {first['points']:.0f} returns (median), {args.sweeps} sweeps\n")
    stages = ["vehicle update", "static cast", "vehicle boxes", "packaging", "sweep"]
    print(f"{'engine':<18}" + "".join(f"{s:>16}" for s in stages) + f"{'sweeps/s':>12}")
    for (engine, threads), r in results.items():
        name = f"{engine} ({'all' if threads == 0 else threads} thr)"
        rate = 1000 / (r["sweep"] + r["vehicle update"])
        print(f"{name:<18}" + "".join(f"{r[s]:>13.2f} ms" for s in stages) + f"{rate:>12.1f}")
    base = results[("open3d", 0)]["static cast"]
    print("\nstatic cast relative to open3d (all threads): "
          + ", ".join(f"{e} ({t or 'all'} thr) {results[(e, t)]['static cast'] / base:.2f}x" for e, t in rows))


if __name__ == "__main__":
    main()
