"""Summarises `.kwy` episode logs, the soccer server's or ours, one markdown row per log.

  python scripts/kwy_summary.py logs/hold.kwy logs/random.kwy ...
  python scripts/kwy_summary.py results/benchmarks_quantised/*.kwy

Each row: the episodes, their mean duration with its 95% t-interval, the median and the
share that ended taken.  The server's logs (`server::keepaway_logging=1`) and the ones
`train.py benchmarks` writes read the same way, so a policy played in the server can be
set beside ours.
"""

import argparse
import math

import numpy as np

from keepaway_mj.experiments import reference, statistics


def summary(path) -> dict:
  """{episodes, mean_s, ci95_s, median_s, taken} of the episode log at `path`."""
  durations, reasons = reference.read_kwy(path)
  if not durations:
    raise ValueError(f"{path} holds no episodes")
  mean, half = statistics.mean_interval(durations) if len(durations) > 1 else (durations[0], math.nan)
  return {"episodes": len(durations), "mean_s": mean, "ci95_s": half,
          "median_s": float(np.median(durations)),
          "taken": float(np.mean(np.asarray(reasons) == "taken"))}


def main():
  p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
  p.add_argument("logs", nargs="+", help=".kwy episode logs")
  args = p.parse_args()
  try:
    rows = [(path, summary(path)) for path in args.logs]
  except (OSError, ValueError) as e:
    raise SystemExit(f"error: {e}") from None
  print("| log | episodes | mean | median | taken |")
  print("|---|---|---|---|---|")
  for path, s in rows:
    print(f"| {path} | {s['episodes']:,} | {statistics.format_interval(s['mean_s'], s['ci95_s'])} "
          f"| {s['median_s']:.2f} s | {100 * s['taken']:.0f}% |")


if __name__ == "__main__":
  main()
