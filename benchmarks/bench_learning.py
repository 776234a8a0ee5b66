"""Speed of a learning run: the whole loop, physics, five players' skills and the learners.

  python benchmarks/bench_learning.py [--hours 1] [--learner q] [--tilings 2001] [--repeats 2]

Takes the `learn` command's LearnConfig flags (an hour of play by default) and prints
cycles per second, the real-time factor (simulated s / wall s) and the wall time 15
simulated hours would take, the best of `repeats` runs, on one core.
"""

import argparse
import dataclasses
import tempfile
import time

from keepaway_mj import cli
from keepaway_mj.configs import flag_type
from keepaway_mj.experiments import learning


def parse(argv=None) -> tuple[learning.LearnConfig, int]:
  """The run's config and the number of timed repeats, from the command line."""
  p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
  cli.add_options(p, learning.LearnConfig)
  p.add_argument("--repeats", type=flag_type(int), default=2, help="timed runs; the best counts")
  p.set_defaults(hours=1.0)       # long enough to time, short enough to repeat
  args = vars(p.parse_args(argv))
  repeats = args.pop("repeats")
  config = learning.LearnConfig(**args)
  try:
    config.check()
  except ValueError as e:
    p.error(str(e))
  return config, repeats


def main(argv=None):
  config, repeats = parse(argv)
  with tempfile.TemporaryDirectory() as out:
    learning.run(dataclasses.replace(config, hours=0.05), f"{out}/warm-up")   # compile untimed
    best = 0.0
    for repeat in range(repeats):
      start = time.perf_counter()
      result = learning.run(config, f"{out}/{repeat}")
      wall = time.perf_counter() - start
      best = max(best, result["sim_hours"] * learning.CYCLES_PER_HOUR / wall)
  print(f"learner={config.learner} tilings={config.tilings}: {best:.0f} cycles/s, "
        f"{best / 10:.0f}x real time; 15 simulated hours take {15 * 36000 / best:.0f} s")


if __name__ == "__main__":
  main()
