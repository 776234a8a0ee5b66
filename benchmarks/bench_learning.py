"""Speed of a learning run: the whole loop, physics, five players' skills and the learners.

  python benchmarks/bench_learning.py [--hours 1] [--learner q] [--tilings 2001] [--repeats 2]

Prints cycles per second, the real-time factor (simulated s / wall s) and the wall
time 15 simulated hours would take, the best of `repeats` runs, on one core.
"""

import argparse
import tempfile
import time

import keepaway_mj  # noqa: F401  (headless MUJOCO_GL)
from keepaway_mj.experiments import learning


def main():
  p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
  p.add_argument("--hours", type=float, default=1.0)
  p.add_argument("--learner", choices=["q", "sarsa"], default="q")
  p.add_argument("--tilings", choices=["2001", "2005"], default="2001")
  p.add_argument("--repeats", type=int, default=2)
  args = p.parse_args()
  gamma = 0.99 if args.learner == "q" else 1.0
  with tempfile.TemporaryDirectory() as out:
    learning.run(learning.LearnConfig(hours=0.05, learner=args.learner, tilings=args.tilings,
                                      gamma=gamma), f"{out}/warm-up")   # compile outside the timing
    best = 0.0
    for repeat in range(args.repeats):
      config = learning.LearnConfig(hours=args.hours, learner=args.learner, tilings=args.tilings,
                                    gamma=gamma)
      start = time.perf_counter()
      result = learning.run(config, f"{out}/{repeat}")
      wall = time.perf_counter() - start
      best = max(best, result["sim_hours"] * learning.CYCLES_PER_HOUR / wall)
  print(f"learner={args.learner} tilings={args.tilings}: {best:.0f} cycles/s, "
        f"{best / 10:.0f}x real time; 15 simulated hours take {15 * 36000 / best:.0f} s")


if __name__ == "__main__":
  main()
