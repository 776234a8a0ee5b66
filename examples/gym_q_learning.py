"""The project's own Q-learner, trained through the gymnasium interface alone.

  python examples/gym_q_learning.py [--hours 4] [--seed 0]

The agent sees only what gymnasium gives it: the deciding forward's state variables as
the observation, `info["forward"]` and `info["cycles"]`.  It keeps one approximator per
forward, as the paper's forwards do.
"""

import argparse

import gymnasium
import numpy as np

import keepaway_mj  # noqa: F401  (registers keepaway_mj/Keepaway-v6)
from keepaway_mj import seeding
from keepaway_mj.configs import flag_type
from keepaway_mj.learning import tilings
from keepaway_mj.learning.q_learning import QLearner


def main():
  p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
  p.add_argument("--hours", type=flag_type(float), default=4.0, help="simulated hours to train")
  p.add_argument("--seed", type=flag_type(int, positive=False), default=0)
  p.add_argument("--alpha", type=flag_type(float), default=0.25, help="step size")
  args = p.parse_args()
  env = gymnasium.make("keepaway_mj/Keepaway-v6")
  learner = QLearner(3, tilings.preset("2001"), alpha=args.alpha,
                     seed=seeding.derive(args.seed, "learner"))
  durations, played = [], 0.0
  obs, info = env.reset(seed=args.seed)
  while played < args.hours * 3600:
    episode = 0.0
    while True:
      action = learner.decide(obs, info["forward"], info["cycles"])
      obs, reward, terminated, truncated, info = env.step(action)
      episode += reward
      if terminated or truncated:
        learner.end_episode(info["cycles"])
        break
    durations.append(episode)
    played += episode
    obs, info = env.reset()
  d = np.array(durations)
  n = min(500, len(d) // 4)
  print(f"Q-learning through gymnasium: {len(d)} episodes; first {n}: {d[:n].mean():.2f} s, "
        f"last {n}: {d[-n:].mean():.2f} s after the first decision")


if __name__ == "__main__":
  main()
