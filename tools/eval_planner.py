#!/usr/bin/env python
"""Evaluate the shipped PPO planner against three baselines on 1 000 seeded initial
states of ``ladfn-waypoint-v0``: success rate (no collision, no road departure), mean
return and mean per-episode reward terms.

    python tools/eval_planner.py [--episodes 1000]
    python tools/eval_planner.py --model runs/ppo_masked.zip    # adds a model you trained
"""

from __future__ import annotations

import argparse
from pathlib import Path

from ladfn_sumo.errors import fail
from ladfn_sumo.planning.evaluate import TERMS, evaluate, greedy, keep_lane, ppo_policy, random_policy
from ladfn_sumo.planning.planner import DEFAULT_MODEL
from ladfn_sumo.planning.training import load_model


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--episodes", type=int, default=1000)
    parser.add_argument("--model", type=Path, action="append", default=[], help="another model to evaluate (repeatable)")
    args = parser.parse_args()
    policies = {}
    for path in [DEFAULT_MODEL, *args.model]:
        if not path.is_file():
            fail(f"{path}: no such model file (train one with python tools/train_planner.py --out ...)")
        model = load_model(path)
        name = "shipped" if path == DEFAULT_MODEL else path.stem
        policies[f"{type(model).__name__} ({name})"] = ppo_policy(model)
    policies.update({"keep-lane": keep_lane, "greedy one-step": greedy, "random": random_policy(0)})
    print(f"{args.episodes} seeded initial states (seeds 0..{args.episodes - 1})\n")
    print("| policy | success % | mean return | " + " | ".join(TERMS) + " |")
    print("|---|---|---|" + "---|" * len(TERMS))
    for name, policy in policies.items():
        ev = evaluate(policy, episodes=args.episodes, seed=0)
        terms = " | ".join(f"{ev.terms[t]:.2f}" for t in TERMS)
        print(f"| {name} | {100 * ev.success_rate:.1f} | {ev.mean_return:.2f} | {terms} |")


if __name__ == "__main__":
    main()
