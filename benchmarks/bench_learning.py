"""Speed of a learning run: the whole loop, physics, five players' skills and the learners.

  python benchmarks/bench_learning.py [--hours 1] [--learner q] [--tilings 2001] [--repeats 2]
                                      [--clock process]

Takes the `learn` command's LearnConfig flags (an hour of play by default) and prints
cycles per second, the real-time factor (simulated s / wall s) and the wall time 15
simulated hours would take, the best of `repeats` runs, on one core.  `--clock process`
times with the process's CPU time instead: on a loaded machine it counts only the
run's own work.
"""

import argparse
import dataclasses
import tempfile
import time

from keepaway_mj import cli
from keepaway_mj.configs import flag_type
from keepaway_mj.experiments import learning
from keepaway_mj.records import curve

CLOCKS = {"wall": time.perf_counter, "process": time.process_time}


def parse(argv=None) -> tuple[learning.LearnConfig, int, str]:
  """The run's config, the number of timed repeats and the clock, from the command line."""
  p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
  cli.add_options(p, learning.LearnConfig)
  p.add_argument("--repeats", type=flag_type(int), default=2, help="timed runs; the best counts")
  p.add_argument("--clock", choices=CLOCKS, default="wall", help="wall or process (CPU) time")
  p.set_defaults(hours=1.0)       # long enough to time, short enough to repeat
  args = vars(p.parse_args(argv))
  repeats, clock = args.pop("repeats"), args.pop("clock")
  config = learning.LearnConfig(**args)
  try:
    config.check()
  except ValueError as e:
    p.error(str(e))
  return config, repeats, clock


def main(argv=None):
  config, repeats, clock_name = parse(argv)
  clock = CLOCKS[clock_name]
  with tempfile.TemporaryDirectory() as out:
    learning.run(dataclasses.replace(config, hours=0.05), f"{out}/warm-up")   # compile untimed
    best = 0.0
    for repeat in range(repeats):
      start = clock()
      result = learning.run(config, f"{out}/{repeat}")
      wall = clock() - start
      best = max(best, result["sim_hours"] * curve.CYCLES_PER_HOUR / wall)
  print(f"learner={config.learner} tilings={config.tilings}: {best:.0f} cycles/s, "
        f"{best / 10:.0f}x real time; 15 simulated hours take {15 * 36000 / best:.0f} s")


if __name__ == "__main__":
  main()
