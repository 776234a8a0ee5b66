"""Summarises `.kwy` episode logs, the soccer server's or ours, one markdown row per log.

  python scripts/kwy_summary.py logs/hold.kwy logs/random.kwy ...
  python scripts/kwy_summary.py results/benchmarks_quantised/*.kwy

Each row: the episodes, their mean duration with its 95% interval, the median and the
share that ended taken, as `train.py benchmarks` measures them (`benchmarks.describe`).  The server's logs (`server::keepaway_logging=1`) and the ones
`train.py benchmarks` writes read the same way, so a policy played in the server can be
set beside ours.
"""

import argparse

from keepaway_mj.experiments import benchmarks, statistics
from keepaway_mj.records import kwy


def summary(path) -> dict:
  """`benchmarks.describe` of the episode log at `path`, as benchmarks.json has it."""
  durations, reasons = kwy.read(path)
  if not durations:
    raise ValueError(f"{path} holds no episodes")
  return benchmarks.describe(durations, reasons)


def main():
  p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
  p.add_argument("logs", nargs="+", help=".kwy episode logs")
  args = p.parse_args()
  try:
    rows = [(path, summary(path)) for path in args.logs]
  except (OSError, ValueError) as e:
    p.exit(2, f"error: {e}\n")      # bad input, as argparse exits for a bad flag
  print("| log | episodes | mean | median | taken |")
  print("|---|---|---|---|---|")
  for path, s in rows:
    print(f"| {path} | {s['episodes']:,} | {statistics.format_interval(s['mean_s'], s['ci95_s'])} "
          f"| {s['median_s']:.2f} s | {100 * s['taken_fraction']:.0f}% |")


if __name__ == "__main__":
  main()
