"""python -m ladfn_sumo.run SCENARIO.sumocfg [--out DIR]

At this stage of the project: drive the ego along its lane at its cruise speed and save
the sensor preview (the closed loop with odometry and the planner comes next).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(prog="python -m ladfn_sumo.run", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("scenario", type=Path)
    parser.add_argument("--out", type=Path, default=Path("results/run"))
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    from ladfn_sumo.errors import LadfnError
    from ladfn_sumo.evaluation.preview import write_preview

    try:
        print(write_preview(args.scenario, args.out / "preview.png", 3.0, args.seed, 45.0))
    except LadfnError as err:
        sys.exit(f"error: {err}")


if __name__ == "__main__":
    main()
