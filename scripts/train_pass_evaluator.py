"""Regenerates keepaway_mj/decisions/pass_evaluator.json, the hand-coded policy's pass evaluator.

  python scripts/train_pass_evaluator.py [--episodes 6000] [--seed 0]

Plays the Random policy (3v2, 20 m, full vision, noise on), labels every pass by
whether a teammate got the ball next, fits a logistic regression on 80% of the passes
and reports its accuracy on the other 20%.  The file records the server physics the
passes played by (`pass_evaluation.physics()`); a test fails once `params` differ from it.
"""

import argparse

import numpy as np
from tqdm import tqdm

import keepaway_mj  # noqa: F401  (headless MUJOCO_GL)
from keepaway_mj.decisions import pass_evaluation
from keepaway_mj.decisions.pass_evaluation import DEFAULT_PATH, PassEvaluator
from keepaway_mj.experiments import passes


def main():
  p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
  p.add_argument("--episodes", type=int, default=6000)
  p.add_argument("--seed", type=int, default=0)
  p.add_argument("--out", default=str(DEFAULT_PATH))
  args = p.parse_args()
  with tqdm(total=args.episodes, desc="simulating passes", unit="episode") as bar:
    x, y = passes.collect(args.episodes, args.seed, progress=bar)
  order = np.random.default_rng(args.seed).permutation(len(y))
  split = int(0.8 * len(y))
  train, test = order[:split], order[split:]
  model = PassEvaluator.fit(x[train], y[train])
  accuracy = lambda idx: float(np.mean((model.probability(x[idx]) >= 0.5) == y[idx]))
  base = float(max(y[test].mean(), 1 - y[test].mean()))
  model.meta = {"passes": int(len(y)), "success_rate": float(y.mean()),
                "train_accuracy": accuracy(train), "test_accuracy": accuracy(test),
                "test_majority_accuracy": base,
                "generated_by": f"python scripts/train_pass_evaluator.py --episodes {args.episodes} "
                                f"--seed {args.seed}",
                "physics": pass_evaluation.physics()}
  model.save(args.out)
  print(f"{len(y)} passes, {y.mean():.1%} succeeded; held-out accuracy "
        f"{model.meta['test_accuracy']:.1%} (always guessing the majority: {base:.1%})")
  print(f"wrote {args.out}")


if __name__ == "__main__":
  main()
