"""Compile the loop's numba kernels into their cache on disk, so that a first run is as
fast as the tenth (``make setup`` runs this; ``python -m ladfn_sumo.compile``).

numba compiles a kernel at its first call and keeps it (``cache=True``) beside its source,
for every later process; a kernel whose source changed compiles again by itself. Two runs
of a few seconds of scene 3 go through the whole loop — LADFN with the default estimator,
Vanilla Stanley + F with the paper's LIDAR-only one — so every kernel a run calls is
compiled for the types it is called with.
"""

from __future__ import annotations

import time
from pathlib import Path

SCENE = Path(__file__).resolve().parent.parent / "scenarios" / "scene3.sumocfg"
RUNS = (("ladfn", False, "loam"), ("stanley", True, "loam-lidar"))  # (method, filter, estimator)
SECONDS = 5.0  # [s] simulated a run: past the first map refits, traffic in sight


def main() -> None:
    from ladfn_sumo.config import load_config
    from ladfn_sumo.loop import ClosedLoop
    from ladfn_sumo.odometry.names import estimator_settings
    from ladfn_sumo.simulation.scenario import load_scenario

    start, compiled = time.perf_counter(), 0.0
    for method, filtered, estimator in RUNS:
        config = load_config(None, {"run": {"method": method, "filter": filtered, "timeout": SECONDS},
                                    "odometry": estimator_settings(estimator)})
        compiled += ClosedLoop(load_scenario(SCENE), config).run().timing.get("compile", 0.0)
    if compiled > 0.0:
        print(f"compiled the loop's numba kernels into their cache: {compiled:.0f} s "
              f"({time.perf_counter() - start:.0f} s with the runs)")
    else:
        print("the loop's numba kernels are compiled already (their cache is current)")


if __name__ == "__main__":
    main()
