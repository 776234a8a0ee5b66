"""The project's own per-keeper Q-learners, each keeper an agent of the PettingZoo env.

  python examples/keepers_q_learning.py [--hours 15] [--seed 0] [--vision full] [--out DIR]

Every keeper at a decision step asks the learner for its own action from its own
observation; every keeper's last decision is settled at the episode's end.  With the same
seed this plays the very episodes of `python train.py learn --seed S --vision V`: the
env plays the same runner with the same task seed, and the learner gets the same calls.
It prints the mean duration of the last 1,000 episodes and, with `--out`, writes the
curve as `learn` does (`curve.csv`: episode, hours, duration_s, reason).
"""

import argparse
import os

import numpy as np

from keepaway_mj import params
from keepaway_mj.adapters.keepers_env import KeepersParallelEnv
from keepaway_mj.atomic import write_text
from keepaway_mj.configs import flag_type
from keepaway_mj.experiments import learning
from keepaway_mj.records import curve
from keepaway_mj.tasks.vision import VISIONS


def train(hours: float, seed: int, vision: str) -> list:
  """Learns for `hours` of simulated time; returns the curve's rows, as `learn` writes them."""
  config = learning.LearnConfig(seed=seed, vision=vision, hours=hours)
  learner = learning.make_learner(config)
  env = KeepersParallelEnv(vision=vision)
  limit = round(hours * curve.CYCLES_PER_HOUR)
  rows, total = [], 0

  def row(cycles, reason):
    nonlocal total
    total += cycles
    rows.append((len(rows), round(total / curve.CYCLES_PER_HOUR, 6),
                 round(cycles * params.TIMING.cycle_s, 1), reason))

  observations, infos = env.reset(seed=seed)
  while total < limit:
    for cycles, reason in infos["keeper_0"]["skipped"]:
      row(cycles, reason)       # ended before any decision; `learn` counts them too
    while env.agents:
      actions = {}
      for i, agent in enumerate(env.agents):
        info = infos[agent]
        actions[agent] = (learner.decide(observations[agent], i, info["cycles"])
                          if info["deciding"] else 0)
      observations, _, _, _, infos = env.step(actions)
    end = infos["keeper_0"]
    learner.end_episode(end["cycles"])
    row(end["cycles"], end["end_reason"])
    if total < limit:
      observations, infos = env.reset()
  return rows


def main():
  p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
  p.add_argument("--hours", type=flag_type(float), default=15.0, help="simulated hours to train")
  p.add_argument("--seed", type=flag_type(int, positive=False), default=0)
  p.add_argument("--vision", choices=VISIONS, default="full")
  p.add_argument("--out", help="folder for curve.csv")
  args = p.parse_args()
  rows = train(args.hours, args.seed, args.vision)
  last = np.array([r[2] for r in rows[-1000:]])
  print(f"per-keeper Q-learning through PettingZoo: {len(rows)} episodes, "
        f"{rows[-1][1]:.2f} simulated h; mean of the last {len(last)}: {last.mean():.2f} s")
  if args.out:
    os.makedirs(args.out, exist_ok=True)
    write_text(os.path.join(args.out, "curve.csv"), curve.text(rows))


if __name__ == "__main__":
  main()
