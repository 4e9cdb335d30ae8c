#!/usr/bin/env python
"""Train the LADFN waypoint policy with PPO (stable-baselines3) on ``ladfn-waypoint-v0``,
on the ``vehicle`` MDP (the default: the loop's speed response, car and van boxes, the
lateral cost) or with ``--variant paper`` on the paper's own MDP, each with its recipe
(``planning.training.RECIPES``): for ``vehicle`` sb3-contrib's MaskablePPO with the
one-step safety mask, kickstarted from the greedy one-step lookahead, 400 000 steps; for
``paper`` plain PPO from scratch, 800 000 steps, as the paper trains it. ``--mask`` /
``--no-mask`` and ``--kickstart`` / ``--no-kickstart`` change a recipe.

The defaults reproduce the shipped model (``ladfn_sumo/planning/models/ladfn_ppo.zip``),
``--variant paper`` the shipped paper-MDP model (``ladfn_ppo_paper.zip``):

    python tools/train_planner.py                          # -> the shipped model's path
    python tools/train_planner.py --variant paper          # -> the shipped paper-MDP model's path
    python tools/train_planner.py --timesteps 50000 --seed 3 --envs 2 --out runs/ppo_s3
    python tools/train_planner.py --no-mask --no-kickstart --out runs/ppo_plain   # vehicle MDP, plain PPO
    python tools/train_planner.py --variant paper --mask --out runs/ppo_masked    # paper MDP, masked

Writes ``OUT.zip`` (the best model by periodic evaluation) and ``OUT.json`` (config, seed,
timesteps, wall time, evaluation on 1 000 seeded states). TensorBoard logs go to
``--tensorboard DIR`` when tensorboard is installed (pip install tensorboard).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SHIPPED = {"vehicle": ROOT / "ladfn_sumo" / "planning" / "models" / "ladfn_ppo",
           "paper": ROOT / "ladfn_sumo" / "planning" / "models" / "ladfn_ppo_paper"}


def main() -> None:
    from ladfn_sumo.errors import check_numbers, fail
    from ladfn_sumo.planning.training import KICKSTART, TrainConfig, train

    defaults = TrainConfig()
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--timesteps", type=int, default=None,
                        help="default: the variant's recipe (vehicle 400 000, paper 800 000)")
    parser.add_argument("--seed", type=int, default=defaults.seed)
    parser.add_argument("--envs", type=int, default=defaults.envs, help="parallel environments")
    parser.add_argument("--variant", choices=["vehicle", "paper"], default=defaults.variant,
                        help="the MDP: vehicle (default: the loop's car) or paper (the paper's own)")
    parser.add_argument("--out", type=Path, default=None,
                        help="output path without suffix (default: the shipped model of --variant)")
    parser.add_argument("--mask", action=argparse.BooleanOptionalAction, default=None,
                        help="MaskablePPO with the one-step safety mask (default: on for vehicle, off for paper)")
    parser.add_argument("--kickstart", action=argparse.BooleanOptionalAction, default=None,
                        help="clone the greedy lookahead first, then PPO with a decaying learning rate "
                             "(default: on for vehicle, off for paper)")
    parser.add_argument("--tensorboard", type=Path, default=None, help="TensorBoard log directory")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    args = parser.parse_args()
    check_numbers(args, timesteps=(">=", 1), seed=(">=", 0), envs=(">=", 1))
    if (args.timesteps is not None and args.timesteps <= 0) or args.envs <= 0:
        fail(f"--timesteps {args.timesteps} / --envs {args.envs}: both must be positive")
    chosen = {"seed": args.seed, "envs": args.envs}
    if args.timesteps is not None:
        chosen["timesteps"] = args.timesteps
    if args.mask is not None:
        chosen["masked"] = args.mask
    if args.kickstart is not None:
        chosen.update(KICKSTART if args.kickstart else {"pretrain_states": 0, "lr_decay": False})
    config = TrainConfig.recipe(args.variant, **chosen)
    out = args.out if args.out is not None else SHIPPED[args.variant]
    result = train(config, out.with_suffix(""), progress_bar=not args.no_progress, tensorboard=args.tensorboard)
    ev = result.card["evaluation"]
    print(f"model {result.model_path}\ncard  {result.card_path}")
    if result.card["pretrain"]:
        print(f"kickstart: {result.card['pretrain']['states']} greedy-labelled states, clone agrees on "
              f"{100 * result.card['pretrain']['agreement']:.1f} %, {result.card['pretrain']['wall_time_s']} s")
    print(f"trained {result.card['algorithm']} {config.timesteps} steps in {result.card['wall_time_s']} s "
          f"({result.card['steps_per_s']} steps/s); success {100 * ev['success_rate']:.1f} %, "
          f"mean return {ev['mean_return']:.2f} on {ev['episodes']} seeded states")
    print(json.dumps(ev["terms"], indent=None))


if __name__ == "__main__":
    main()
