"""Transfer 3v2 → 4v3 (Taylor, Stone & Liu 2007): hours to a threshold, with and without.

  python benchmarks/bench_transfer.py --threshold-from results/benchmarks-4v3/benchmarks.json \
      [--seeds 0 1 2] [--source-hours 3] [--target-hours 10] [--window 500] [--out results/transfer]

For each seed: a 3v2 run (20 m) of `--source-hours`, then two 4v3 runs (25 m) of
`--target-hours`, one from scratch and one started from that 3v2 run (`learn --init-from`).
Each run's time to threshold is the simulated hours at which the mean of its last `window`
episodes first reaches the threshold: the hand-coded (2001) policy's mean in the benchmarks
file given (`train.py benchmarks --keepers 4 --takers 3 --region 25`).  With transfer it is
also given counting the 3v2 hours, as Taylor et al. count it, beside the mean of the first
`window` episodes (the start transfer gives) and of the last.  Writes into `--out` the runs'
folders, `table.md` (per seed and mean ± 95% interval over seeds), `transfer.png` and
`measurement.json` (every number, and the CPU and wall seconds each run took in this call).  A run
already finished there is read back, not rerun (`read_back` in its cost).
"""

import argparse
import dataclasses
import json
import math
import pathlib
import time

import numpy as np

from keepaway_mj import atomic
from keepaway_mj.configs import flag_type
from keepaway_mj.decisions.policies import POLICIES
from keepaway_mj.experiments import curves, figures, learning, statistics
from keepaway_mj.records import curve

SOURCE = dict(keepers=3, takers=2, region=20.0)
TARGET = dict(keepers=4, takers=3, region=25.0)
KINDS = ("scratch", "transfer")
LABELS = {"scratch": "4v3 from scratch", "transfer": "4v3 from the 3v2 weights (transfer)"}


def parse(argv=None) -> argparse.Namespace:
  p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
  p.add_argument("--threshold-from", required=True, metavar="BENCHMARKS.json",
                 help="a 4v3 benchmarks.json: its hand-coded (2001) mean is the threshold")
  p.add_argument("--seeds", type=flag_type(int, positive=False), nargs="+", default=[0, 1, 2])
  p.add_argument("--source-hours", type=flag_type(float), default=3.0, help="3v2 hours")
  p.add_argument("--target-hours", type=flag_type(float), default=10.0, help="4v3 hours")
  p.add_argument("--window", type=flag_type(int), default=500, help="episodes averaged")
  p.add_argument("--out", default="results/transfer", help="the results folder")
  return p.parse_args(argv)


def learn(config: learning.LearnConfig, out: pathlib.Path) -> dict:
  """Runs `config` into `out` (or reads it back if finished there); its rows and its cost here."""
  cpu, wall = time.process_time(), time.perf_counter()
  read_back = (out / "summary.json").is_file()
  learning.run(config, out, resume=(out / "checkpoint.npz").is_file())
  return {"rows": curve.read(out / "curve.csv"), "read_back": read_back,
          "cpu_s": time.process_time() - cpu, "wall_s": time.perf_counter() - wall}


def hours_to(rows, threshold: float, window: int) -> float:
  """Simulated hours when the mean of the last `window` episodes first reaches `threshold`."""
  hours, mean = curves.moving_average(rows, min(window, len(rows)))
  reached = np.flatnonzero(mean >= threshold)
  return float(hours[reached[0]]) if len(reached) else math.nan


def cell(values) -> str:
  """Mean ± 95% interval over seeds, or how many seeds never reached the threshold."""
  missed = sum(math.isnan(v) for v in values)
  if missed:
    return f"not reached by {missed} of {len(values)}"
  return statistics.format_interval(*statistics.mean_interval(values), unit=" h", digits=1)


def table(results: dict, args, threshold: float) -> str:
  """The markdown table: per seed, then the mean ± 95% interval over seeds."""
  hour = lambda h: "not reached" if math.isnan(h) else f"{h:.1f}"
  w = args.window
  lines = [f"| seed | hours to {threshold:.2f} s: from scratch | with transfer: 4v3 hours | "
           f"with transfer: 4v3 + {args.source_hours:g} h of 3v2 | first {w} episodes: from "
           f"scratch | with transfer | last {w}: 3v2 | last {w}: from scratch | with transfer |",
           "|---|---|---|---|---|---|---|---|---|"]
  hours_keys = ("scratch_h", "transfer_h", "transfer_total_h")
  seconds_keys = ("scratch_first_s", "transfer_first_s", "source_final_s", "scratch_final_s",
                  "transfer_final_s")
  for s in args.seeds:
    r = results[s]
    lines.append(f"| {s} | " + " | ".join([hour(r[k]) for k in hours_keys] +
                                         [f"{r[k]:.2f} s" for k in seconds_keys]) + " |")
  seconds = lambda v: statistics.format_interval(*statistics.mean_interval(v))
  over = lambda k: [results[s][k] for s in args.seeds]
  lines.append("| mean ± 95% | " + " | ".join([cell(over(k)) for k in hours_keys] +
                                              [seconds(over(k)) for k in seconds_keys]) + " |")
  return "\n".join(lines) + "\n"


def figure(rows: dict, args, threshold: float, path) -> None:
  """Both 4v3 curves' moving averages over seeds, with 95% bands, and the threshold."""
  import matplotlib
  matplotlib.use("Agg")
  import matplotlib.pyplot as plt
  grid = np.linspace(0.0, args.target_hours, 400)
  fig, ax = plt.subplots(figsize=(7.5, 4.5))
  for kind, color in zip(KINDS, ("tab:blue", "tab:orange")):
    mean, half = statistics.band([curves.smoothed(r, args.window, grid) for r in rows[kind]], grid)
    ax.plot(grid, mean, color=color, label=LABELS[kind])
    ax.fill_between(grid, mean - half, mean + half, color=color, alpha=0.25, linewidth=0)
    if kind == "transfer":
      ax.plot(grid + args.source_hours, mean, color=color, linestyle="--",
              label=f"the same, counting the {args.source_hours:g} h of 3v2 training")
  ax.axhline(threshold, color="black", linestyle=":",
             label=f"{POLICIES.label('hand')} in 4v3: {threshold:.2f} s")
  ax.set_xlim(0.0, args.target_hours + args.source_hours)
  ax.set_xlabel("training time (simulated hours)")
  shortest = min(len(r) for kind in KINDS for r in rows[kind])
  ax.set_ylabel(f"episode length (s), mean of the last {min(args.window, shortest):,} episodes")
  ax.set_title(f"4 vs 3 keepaway (25 m): Q-learning with and without transfer from 3 vs 2\n"
               f"mean over {len(args.seeds)} seeds and its 95% band", fontsize=10)
  ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=2, frameon=False)
  ax.grid(alpha=0.3)
  figures.save(fig, path)
  plt.close(fig)


def main(argv=None) -> None:
  args = parse(argv)
  threshold = float(json.loads(pathlib.Path(args.threshold_from).read_text())["hand"]["mean_s"])
  out = pathlib.Path(args.out)
  results, rows, cost = {}, {k: [] for k in KINDS}, {}
  for seed in args.seeds:
    base = learning.LearnConfig(seed=seed, window=args.window)
    source_dir = out / f"3v2-seed{seed}"
    runs = {"source": learn(dataclasses.replace(base, hours=args.source_hours, **SOURCE),
                            source_dir)}
    target = dataclasses.replace(base, hours=args.target_hours, **TARGET)
    runs["scratch"] = learn(target, out / f"4v3-scratch-seed{seed}")
    runs["transfer"] = learn(dataclasses.replace(target, init_from=str(source_dir)),
                             out / f"4v3-transfer-seed{seed}")
    mean = lambda kind, part: float(np.mean([r[2] for r in runs[kind]["rows"][part]]))
    last, first = slice(-args.window, None), slice(None, args.window)
    results[seed] = {"scratch_h": hours_to(runs["scratch"]["rows"], threshold, args.window),
                     "transfer_h": hours_to(runs["transfer"]["rows"], threshold, args.window),
                     "scratch_first_s": mean("scratch", first),
                     "transfer_first_s": mean("transfer", first),
                     "source_final_s": mean("source", last),
                     "scratch_final_s": mean("scratch", last),
                     "transfer_final_s": mean("transfer", last)}
    results[seed]["transfer_total_h"] = results[seed]["transfer_h"] + args.source_hours
    for k in KINDS:
      rows[k].append(runs[k]["rows"])
    cost[seed] = {k: {"episodes": len(v["rows"]), "read_back": v["read_back"],
                      "cpu_s": round(v["cpu_s"], 1), "wall_s": round(v["wall_s"], 1)}
                  for k, v in runs.items()}
    print(f"seed {seed}: {results[seed]} {cost[seed]}", flush=True)
  text = table(results, args, threshold)
  atomic.write_text(out / "table.md", text)
  figure(rows, args, threshold, out / "transfer.png")
  atomic.write_json(out / "measurement.json", {"threshold_s": threshold, "args": vars(args),
                                               "results": results, "cost": cost})
  print(text)


if __name__ == "__main__":
  main()
