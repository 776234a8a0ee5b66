"""Sets learning runs beside the keepaway framework's own run, measured as its winsum does.

  python scripts/framework_reference.py results/framework_run [more run or sweep folders]
  python scripts/framework_reference.py --kwy example.kwy     # a server .kwy log

Every `curve.csv` under the folders given (a sweep's greedy evaluations left out) is one
run; a `.kwy` log is one run too.  Prints a markdown table: the mean over runs, with its
95% t-interval, of the 1,000-episode window at each hour since the first window ended,
the first 500 episodes and the share of episodes taken, beside the framework's
(`keepaway_mj.experiments.reference`).
"""

import argparse
import math
import pathlib

from keepaway_mj.experiments import reference, statistics
from keepaway_mj.records import curve, kwy


def runs(folders, kwys) -> list:
  """(durations, reasons) of every run found."""
  found = []
  for folder in folders:
    curves = sorted(p for p in pathlib.Path(folder).rglob("curve.csv") if "greedy" not in p.parts)
    if not curves:
      raise SystemExit(f"no curve.csv under {folder}")
    for path in curves:
      rows = curve.read(path)
      found.append(([r[2] for r in rows], [r[3] for r in rows]))
  found += [kwy.read(k) for k in kwys]
  return found


def measure(durations, reasons) -> dict:
  windows = reference.winsum(durations)
  return {**{f"{h} h": s for h, s in windows.items()},
          "first 500": sum(durations[:500]) / min(500, len(durations)),
          "taken, first 1,000": reference.taken_share(reasons, durations),
          "taken at 15 h": reference.taken_share(reasons, durations, hours=15)}


def cell(column: str, value: float, half: float = math.nan) -> str:
  """A table cell: seconds to 2 decimals, shares in whole per cent, with ± half if known."""
  if column.startswith("taken"):
    return statistics.format_interval(100 * value, 100 * half, "%", 0)
  return statistics.format_interval(value, half)


def main():
  p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
  p.add_argument("folders", nargs="*", help="run or sweep folders")
  p.add_argument("--kwy", action="append", default=[], help="a .kwy episode log")
  args = p.parse_args()
  if not args.folders and not args.kwy:
    p.error("give a folder or --kwy")
  measured = [measure(*run) for run in runs(args.folders, args.kwy)]
  f = reference.FRAMEWORK
  theirs = {**{f"{h} h": s for h, s in f["window_s"].items()}, "first 500": f["first_500_s"],
            "taken, first 1,000": f["taken_first_1000"], "taken at 15 h": f["taken_15h"]}
  columns = list(theirs)
  print("| run | " + " | ".join(columns) + " |")
  print("|---" * (len(columns) + 1) + "|")
  print("| framework (tools/example.kwy) | " + " | ".join(cell(c, theirs[c]) for c in columns) + " |")
  ours = []
  for c in columns:
    values = [m[c] for m in measured if c in m and not math.isnan(m[c])]
    if not values:
      ours.append("—")
      continue
    mean, half = statistics.mean_interval(values)
    ours.append(cell(c, mean, half))
  print(f"| ours ({len(measured)} run{'s' * (len(measured) != 1)}) | " + " | ".join(ours) + " |")


if __name__ == "__main__":
  main()
