#!/usr/bin/env python
"""Train the LADFN waypoint policy with PPO (stable-baselines3) on ``ladfn-waypoint-v0``
as the paper does; ``--mask`` trains sb3-contrib's MaskablePPO with the one-step safety
mask instead; ``--kickstart`` first clones the greedy one-step lookahead into the policy
and then trains PPO with a learning rate falling to 0. The last two beat greedy in the
MDP and collide in the closed loop (README, Planner evaluation).

The defaults reproduce the shipped model (``ladfn_sumo/planning/models/ladfn_ppo.zip``):

    python tools/train_planner.py                          # -> the shipped model's path
    python tools/train_planner.py --timesteps 50000 --seed 3 --envs 2 --out runs/ppo_s3
    python tools/train_planner.py --mask --out runs/ppo_masked     # the safety-masked variant
    python tools/train_planner.py --kickstart --out runs/ppo_kickstart   # the kickstarted variant

Writes ``OUT.zip`` (the best model by periodic evaluation) and ``OUT.json`` (config, seed,
timesteps, wall time, evaluation on 1 000 seeded states). TensorBoard logs go to
``--tensorboard DIR`` when tensorboard is installed (pip install tensorboard).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SHIPPED = ROOT / "ladfn_sumo" / "planning" / "models" / "ladfn_ppo"


def main() -> None:
    from ladfn_sumo.errors import fail
    from ladfn_sumo.planning.training import KICKSTART, TrainConfig, train

    defaults = TrainConfig()
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--timesteps", type=int, default=defaults.timesteps)
    parser.add_argument("--seed", type=int, default=defaults.seed)
    parser.add_argument("--envs", type=int, default=defaults.envs, help="parallel environments")
    parser.add_argument("--out", type=Path, default=SHIPPED, help="output path without suffix")
    parser.add_argument("--mask", action="store_true", help="MaskablePPO with the one-step safety mask (see README: it collides in the closed loop)")
    parser.add_argument("--kickstart", action="store_true", help="clone the greedy lookahead first, then PPO with a decaying learning rate (see README: it collides in scene 2)")
    parser.add_argument("--tensorboard", type=Path, default=None, help="TensorBoard log directory")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    args = parser.parse_args()
    if args.timesteps <= 0 or args.envs <= 0:
        fail(f"--timesteps {args.timesteps} / --envs {args.envs}: both must be positive")
    config = TrainConfig(timesteps=args.timesteps, seed=args.seed, envs=args.envs, masked=args.mask,
                         **(KICKSTART if args.kickstart else {}))
    result = train(config, args.out.with_suffix(""), progress_bar=not args.no_progress, tensorboard=args.tensorboard)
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
