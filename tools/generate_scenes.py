#!/usr/bin/env python
"""Generate a family of scenes from the scene rules (ladfn_sumo.scenes.rules):
ordinary SUMO scenario folders, one a scene, to run with python -m ladfn_sumo.run or
compare with tools/reproduce_paper.py --scenes DIR.

    python tools/generate_scenes.py --seed 0 --count 20 --out scenarios/family0
    python tools/reproduce_paper.py --scenes scenarios/family0 --jobs 2 --out results/family0
    python tools/generate_scenes.py --paper --out runs/paper_scenes    # the paper's five, by the rules
    python tools/generate_scenes.py --paper --install --overwrite     # ... as the shipped scenes

Scene k of family seed S is drawn from numpy's default_rng([S, k]) alone: road (3-4
lanes, straight or one bend), rich blocks (buildings, facades in the rules' band, one
side at a time) and poor stretches, and for about 60 % of the scenes one or two vans
accompanying the ego at its cruise speed. OUT/family.txt lists every scene's layout.
An existing OUT is refused (a family is generated once); --overwrite replaces it.
--paper --install writes the five where the shipped scenes live instead: networks/<name>/
(the road's sources, its net and its world) and scenarios/<name>.sumocfg (+ .rou.xml);
the scenes they replaced stay in scenarios/v1 and networks/v1.
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
import tempfile
from contextlib import contextmanager
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

from ladfn_sumo.errors import LadfnError, fail, interrupted, interruptible


def main(argv=None) -> None:
    interruptible()
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seed", type=int, default=None, help="the family's seed")
    parser.add_argument("--count", type=int, default=None, help="scenes to draw")
    parser.add_argument("--paper", action="store_true", help="the paper's five scenes (scenes.PAPER) instead")
    parser.add_argument("--out", type=Path, help="the folder to write (one sub-folder a scene)")
    parser.add_argument("--install", action="store_true",
                        help="with --paper: write them as the shipped scenes (networks/, scenarios/)")
    parser.add_argument("--overwrite", action="store_true", help="replace an existing --out (or shipped scenes)")
    args = parser.parse_args(argv)
    if args.install:
        if not args.paper or args.out is not None:
            fail("--install writes the paper's five as the shipped scenes: give --paper --install, without --out")
        return install(args.overwrite)
    if args.out is None:
        fail("--out DIR: required (the folder to write), or --paper --install")
    family = args.seed is not None or args.count is not None
    if args.paper == family:
        fail("give --seed S --count N (a family) or --paper (the five scenes)" + (", not both" if args.paper else ""))
    if not args.paper and (args.seed is None or args.count is None or args.count <= 0):
        fail(f"--seed {args.seed} --count {args.count}: a family needs a seed and a positive count")
    if args.out.exists() and not args.overwrite:
        fail(f"--out {args.out}: exists; a family is generated once (pass --overwrite to replace it)")
    from ladfn_sumo.scenes import rules as scenes
    from ladfn_sumo.scenes.road import netconvert

    tool = netconvert()
    args.out.parent.mkdir(parents=True, exist_ok=True)
    with staged(args.out.parent, f".{args.out.name}.", "nothing was written") as stage:
        if args.paper:
            layouts = list(scenes.PAPER.values())
            what = "the paper's five scenes (python tools/generate_scenes.py --paper)"
        else:
            layouts = [scenes.draw(args.seed, k) for k in range(args.count)]
            what = (f"family seed {args.seed}, {args.count} scenes (python tools/generate_scenes.py --seed {args.seed} "
                    f"--count {args.count})")
        for layout in layouts:
            scenes.write(layout, stage / layout.name, tool)
        (stage / "family.txt").write_text(what + "\n" + "".join(layout.describe() + "\n" for layout in layouts))
        if args.out.exists():
            shutil.rmtree(args.out)
        stage.rename(args.out)  # all of it or nothing: an interrupted run leaves no half-written family
    print(f"{len(layouts)} scenes in {args.out} (layouts: {args.out / 'family.txt'}); "
          f"run them with: python tools/reproduce_paper.py --scenes {args.out}")


@contextmanager
def staged(parent: Path, prefix: str, interrupted_says: str):
    """A staging folder in ``parent``, removed afterwards; Ctrl-C and a refused layout end
    the tool with one line (``interrupted_says``: what an interruption leaves)."""
    stage = Path(tempfile.mkdtemp(dir=parent, prefix=prefix))
    try:
        yield stage
    except KeyboardInterrupt:
        interrupted(interrupted_says)
    except LadfnError as err:
        fail(str(err))
    finally:
        shutil.rmtree(stage, ignore_errors=True)


def install(overwrite: bool) -> None:
    """scenes.PAPER written as networks/<name>/ and scenarios/<name>.sumocfg, staged first."""
    from ladfn_sumo.scenes import rules as scenes
    from ladfn_sumo.scenes.road import netconvert

    names = list(scenes.PAPER)
    targets = [ROOT / "networks" / n for n in names] + [ROOT / "scenarios" / f"{n}.{x}" for n in names
                                                           for x in ("sumocfg", "rou.xml")]
    present = [t for t in targets if t.exists()]
    if present and not overwrite:
        fail(f"{present[0].relative_to(ROOT)}: exists; pass --overwrite to replace the shipped scenes")
    tool = netconvert()
    with staged(ROOT, ".install.", "the scenes not yet moved are the previous ones") as stage:
        for name, layout in scenes.PAPER.items():
            scenes.write(layout, stage / "networks" / name, tool, sumocfg=stage / "scenarios" / f"{name}.sumocfg")
        for target in targets:  # the sumocfg's paths (../networks/<name>/...) hold after the move
            if target.is_dir():
                shutil.rmtree(target)
            (stage / target.relative_to(ROOT)).replace(target)
    # the nets again from their moved sources, as tools/build_networks.py builds every shipped network
    subprocess.run([sys.executable, str(ROOT / "tools" / "build_networks.py"), *names], check=True, capture_output=True)
    print(f"{len(names)} scenes: networks/<name>/ and scenarios/<name>.sumocfg for {', '.join(names)}")


if __name__ == "__main__":
    main()
