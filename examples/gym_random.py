"""A random agent on the gymnasium interface: the baseline for gym_q_learning.py.

  python examples/gym_random.py [--hours 2] [--seed 0]
"""

import argparse

import gymnasium
import numpy as np

import keepaway_mj  # noqa: F401  (registers keepaway_mj/Keepaway-v6)
from keepaway_mj.configs import flag_type


def main():
  p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
  p.add_argument("--hours", type=flag_type(float), default=2.0, help="simulated hours to play")
  p.add_argument("--seed", type=flag_type(int, positive=False), default=0)
  args = p.parse_args()
  env = gymnasium.make("keepaway_mj/Keepaway-v6")
  env.action_space.seed(args.seed)
  durations, played = [], 0.0
  obs, info = env.reset(seed=args.seed)
  while played < args.hours * 3600:
    episode = 0.0
    while True:
      obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
      episode += reward
      if terminated or truncated:
        break
    durations.append(episode)
    played += episode
    obs, info = env.reset()
  print(f"random: {len(durations)} episodes, mean {np.mean(durations):.2f} s after the first "
        f"decision")


if __name__ == "__main__":
  main()
