#!/usr/bin/env python
"""Write a scenario (.sumocfg and its routes) for any SUMO network: the ego's route, its
start and the traffic around it.

    python tools/make_scenario.py networks/mine/mine.net.xml --poly networks/mine/mine.poly.xml \\
        --length 150 --traffic van:left:+6:8 --traffic car:right:+15:7 --out scenarios/mine.sumocfg
    python tools/make_scenario.py grid.net.xml --from A0A1 --to C2C3 --random-traffic 3 --seed 1 \\
        --out scenarios/grid.sumocfg
    python -m ladfn_sumo.run scenarios/mine.sumocfg

The ego's route is sumolib's shortest path from --from to --to, or the straightest way on
from --from (default: the longest edge cars may use) for --length metres plus the 40 m
the goal needs beyond it. The ego starts from rest in the middle car lane of its first
edge (the right one of two; --lane to choose). Traffic: --traffic TYPE:LANE:GAP:SPEED,
repeatable - TYPE car or van, LANE left, right, same or a signed count of lanes left of
the ego's (-1 = right), GAP the metres its front starts ahead of the ego's (negative:
behind), SPEED its top speed [m/s], kept exactly (speedDev 0) - these drive the ego's
route and start from rest with it; or --random-traffic N --seed S: cars and vans spread
along the whole route, each driving it on from where it starts. --cross-traffic N adds
vehicles on other ways through the route's junctions (departing within the first 40 s).
A route that turns back (a U-turn) or whose edges no lane connects is refused. SUMO
drives every vehicle but the ego.

    python tools/make_scenario.py grid.net.xml --from A0A1 --to B2C2 --random-traffic 3 --cross-traffic 4 \
        --seed 1 --out grid.sumocfg
"""

from __future__ import annotations

import argparse
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

from ladfn_sumo.errors import LadfnError, check_numbers, fail


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("net", type=Path, help="a SUMO .net.xml")
    parser.add_argument("--poly", type=Path, action="append", default=[], help="polygon/POI file(s) for the world")
    parser.add_argument("--from", dest="start", default=None, metavar="EDGE", help="the ego's first edge")
    parser.add_argument("--to", dest="goal", default=None, metavar="EDGE", help="the ego's last edge (shortest path)")
    parser.add_argument("--length", type=float, default=None, metavar="M", help="metres to drive (ladfn.run_length)")
    parser.add_argument("--lane", type=int, default=None,
                        help="the ego's start lane index (default: the middle car lane)")
    parser.add_argument("--speed", type=float, default=8.0, help="the ego's cruise speed [m/s] (ladfn.speed)")
    parser.add_argument("--traffic", action="append", default=[], metavar="TYPE:LANE:GAP:SPEED")
    parser.add_argument("--random-traffic", type=int, default=0, metavar="N",
                        help="N random cars and vans along the ego's route")
    parser.add_argument("--cross-traffic", type=int, default=0, metavar="N",
                        help="N cars and vans on other ways through the route's junctions")
    parser.add_argument("--seed", type=int, default=0, help="of --random-traffic")
    parser.add_argument("--out", type=Path, required=True, help="the .sumocfg to write (routes beside it)")
    parser.add_argument("--overwrite", action="store_true", help="replace an existing --out")
    args = parser.parse_args(argv)
    check_numbers(args, length=(">", 0), speed=(">", 0), lane=(">=", 0), random_traffic=(">=", 0),
                  cross_traffic=(">=", 0), seed=(">=", 0))
    try:
        print(make(args))
    except LadfnError as err:
        fail(str(err))


def make(args) -> str:
    from ladfn_sumo.scenes import authoring
    from ladfn_sumo.simulation.scenario import load_scenario

    if args.out.suffix != ".sumocfg":
        raise authoring.AuthoringError(f"--out {args.out}: name a .sumocfg file")
    if args.out.exists() and not args.overwrite:
        raise authoring.AuthoringError(f"--out {args.out}: exists; pass --overwrite to replace it")
    for path in (args.net, *args.poly):
        if not path.is_file():
            raise authoring.AuthoringError(f"{path}: no such file")
    if args.length is not None and args.length <= 0:
        raise authoring.AuthoringError(f"--length {args.length:g}: give a positive length")
    if args.random_traffic and args.traffic:
        raise authoring.AuthoringError("give --traffic or --random-traffic, not both")
    for flag, value in (("--random-traffic", args.random_traffic), ("--cross-traffic", args.cross_traffic),
                        ("--seed", args.seed)):
        if value < 0:
            raise authoring.AuthoringError(f"{flag} {value}: give 0 or more")
    net = authoring.read_net(args.net)
    route = authoring.ego_route(net, args.start, args.goal, args.length)
    traffic = [authoring.Traffic.parse(spec) for spec in args.traffic]
    others = authoring.spread_traffic(args.random_traffic, args.seed, route, authoring.DEPART) \
        if args.random_traffic else []
    others += authoring.crossing_traffic(args.cross_traffic, args.seed, route)
    routes = authoring.write_scenario(args.out, args.net, args.poly, route, args.length, traffic, args.speed, args.lane,
                                      others=others)
    scenario = load_scenario(args.out)  # what the loop will read, checked now
    length = f"{args.length:g} m" if args.length else "the route less 40 m"
    return (f"{args.out} and {routes.name}: the ego on {len(scenario.ego_route)} edges "
            f"({route[0].getID()} .. {route[-1].getID()}), {length} to drive, {len(traffic) + len(others)} other "
            "vehicles; "
            f"run it with: python -m ladfn_sumo.run {args.out}")


if __name__ == "__main__":
    main()
