#!/usr/bin/env python
"""Write a PNG to check the world and the sensor by eye: the world from above (buildings,
trees, road, vehicles) with one sweep coloured by label, and a side view of the rings.

The ego drives along its start lane at its cruise speed for ``--time`` seconds of SUMO
traffic, then the picture is taken.

    python tools/preview_world.py scenarios/scene3.sumocfg --time 3 --out preview.png
"""

from __future__ import annotations

import argparse
from pathlib import Path

from ladfn_sumo.errors import LadfnError, check_numbers, fail


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("scenario", type=Path, help="a SUMO .sumocfg")
    parser.add_argument("--time", type=float, default=2.0, help="seconds to drive before the picture [s]")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--lidar-range", type=float, default=45.0, help="[m]")
    parser.add_argument("--out", type=Path, default=Path("preview.png"))
    args = parser.parse_args()
    check_numbers(args, time=(">=", 0), seed=(">=", 0), lidar_range=(">", 0))
    from ladfn_sumo.simulation.scenario import load_scenario

    try:
        load_scenario(args.scenario)  # a wrong file is one line before the world's imports
    except LadfnError as err:
        fail(str(err))
    from ladfn_sumo.experiments.preview import write_preview

    try:
        print(write_preview(args.scenario, args.out, args.time, args.seed, args.lidar_range))
    except LadfnError as err:
        fail(str(err))


if __name__ == "__main__":
    main()
