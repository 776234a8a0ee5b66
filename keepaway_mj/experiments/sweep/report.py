"""A sweep's report: every finished job's results read and checked, then tables and curves over seeds.

Writes summary.csv and summary.md (one row per setting), seeds.csv (one row per run),
curves.png and sweep.json.
"""

import csv
import dataclasses
import io
import itertools
import json
import math
import pathlib
import reprlib

import numpy as np

from keepaway_mj import atomic
from keepaway_mj.decisions.policies import POLICIES
from keepaway_mj.experiments import curves, figures, statistics
from keepaway_mj.experiments.sweep.jobs import BenchmarkJob, game_name
from keepaway_mj.records import curve

GRID_POINTS = 301       # the common simulated-hours grid of the curves


# What the summaries read from each kind of job's summary.json, and what each must be:
# "positive" for a divisor; "or null" where one episode's interval is written as null.
RUN_SUMMARY = {"episodes": "count", "first_500_mean_s": "number", "final_mean_s": "number",
               "hold_fraction": "number", "cycles_per_s": "number"}
GREEDY_SUMMARY = {"mean_s": "number", "ci95_s": "number or null"}
BENCHMARK_SUMMARY = {"mean_s": "positive"}
FIRST = int("first_500_mean_s".split("_")[1])      # the episodes that key's mean holds at most


def _read(path, fields: dict) -> dict:
  """A finished job's summary.json, its `fields` checked; ValueError naming the file if damaged."""
  path = pathlib.Path(path)
  damaged = f"{path} is damaged (delete it and run the sweep again to remake it)"
  try:
    data = json.loads(path.read_text())
  except FileNotFoundError:
    raise ValueError(f"{path} is missing") from None
  except OSError as e:
    raise ValueError(f"{path} cannot be read: {e.strerror}") from None
  except ValueError as e:      # JSON's and UTF-8's errors
    raise ValueError(f"{damaged}: not JSON ({e})") from None
  if not isinstance(data, dict):
    raise ValueError(f"{damaged}: not a JSON object")
  for key, kind in fields.items():
    if key not in data:
      raise ValueError(f"{damaged}: it lacks {key!r}")
    value = data[key]
    number = (not isinstance(value, bool) and isinstance(value, (int, float))
              and math.isfinite(value))
    ok = {"count": number and isinstance(value, int) and value >= 0,
          "positive": number and value > 0,
          "number or null": number or value is None}.get(kind, number)
    if not ok:
      wanted = {"count": "a count", "positive": "a positive number"}.get(kind, f"a finite {kind}")
      raise ValueError(f"{damaged}: {key!r} is {reprlib.repr(value)}, not {wanted}")
  return data


def summarize(config, settings: dict, policies, jobs: dict, lost=(), title=None) -> dict:
  """Reads every finished job's files and writes the summaries of the sweep (`RunsConfig`
  `config`); returns sweep.json's content."""
  root = pathlib.Path(config.out)
  bench, games = {}, {}      # game name -> policy -> per-seed means; game name -> settings
  for job in jobs.values():
    if isinstance(job, BenchmarkJob):
      games[game_name(job.game)] = figures.game_settings(job.game)
      bench.setdefault(game_name(job.game), {}).setdefault(job.policy, []).append(
          _read(root / job.folder / "summary.json", BENCHMARK_SUMMARY)["mean_s"])
  labels, _ = figures.labels(settings)
  # What every run plays alike, its game's settings included: the title's and the table's note.
  shared = figures.label({**figures.common(games), **figures.common(settings)})
  seeds, rows, played = [], [], {}       # all read and checked before anything is written
  for name, s in settings.items():
    runs = []
    for k in range(config.seeds):
      job = jobs[f"{name}/seed_{k}"]
      r = _read(root / job.folder / "summary.json", RUN_SUMMARY)
      g = _read(root / job.folder / "greedy" / "summary.json", GREEDY_SUMMARY)
      played.setdefault(name, []).append(_curve(root / job.folder, r["episodes"]))
      hand = bench[game_name(job.config.game())]["hand"][k]
      runs.append({"setting": name, "label": labels[name], "seed_index": k,
                   "seed": job.config.seed, "episodes": r["episodes"], "first_500_mean_s": r["first_500_mean_s"],
                   "final_mean_s": r["final_mean_s"], "greedy_mean_s": g["mean_s"],
                   "greedy_ci95_s": g["ci95_s"], "hand_mean_s": hand,
                   "final_over_hand": r["final_mean_s"] / hand,
                   "hold_fraction": r["hold_fraction"], "cycles_per_s": r["cycles_per_s"],
                   # runs finished before keepaway-mj reported it have none
                   "compile_s": r.get("compile_s", math.nan)})
    seeds += runs
    rows.append(_row(name, labels[name], s, runs, jobs[f"{name}/seed_0"].config))
  result = {"config": dataclasses.asdict(config), "settings": settings, "shared": shared,
            "games": figures.labels(games)[0],
            "benchmarks": {t: {p: dict(zip(("mean_s", "ci95_s"), statistics.mean_interval(v)),
                                       per_seed=v) for p, v in by_policy.items()}
                           for t, by_policy in bench.items()},
            "summary": rows, "seeds": seeds, "lost_workers": list(lost)}
  keys = list(dict.fromkeys(k for s in settings.values() for k in s))
  atomic.write_text(root / "summary.csv", _csv(rows, ["setting", "label", *keys]))
  atomic.write_text(root / "seeds.csv", _csv(seeds, []))
  atomic.write_text(root / "summary.md", markdown(result))
  plot(config, played, result, root / "curves.png", title)
  atomic.write_json(root / "sweep.json", result)
  return result


def _row(name: str, label: str, settings: dict, runs: list, config) -> dict:
  """One setting's statistics over its seeds."""
  final = [r["final_mean_s"] for r in runs]
  hand = [r["hand_mean_s"] for r in runs]
  row = {"setting": name, "label": label, **settings, "seeds": len(runs), "window": config.window}
  for key, values in (("final", final), ("greedy", [r["greedy_mean_s"] for r in runs]),
                      ("hand", hand), ("final_over_hand", [r["final_over_hand"] for r in runs])):
    row[f"{key}_mean"], row[f"{key}_ci95"] = statistics.mean_interval(values)
  test = statistics.welch(final, hand)
  row.update(welch_t=test["t"], welch_df=test["df"], p_value=test["p"])
  return row


def _csv(rows: list, first: list) -> str:
  out = io.StringIO()
  fields = list(dict.fromkeys([*first, *(k for r in rows for k in r)]))
  writer = csv.DictWriter(out, fields, lineterminator="\n")
  writer.writeheader()
  writer.writerows(rows)
  return out.getvalue()


def last_window(result: dict) -> str:
  """The episodes the runs' final means hold: "last 1,000 episodes", "last 380 episodes"."""
  window = result["summary"][0]["window"] if result["summary"] else 0
  return figures.window("last", window, [r["episodes"] for r in result["seeds"]])


def first_window(result: dict) -> str:
  """The episodes the runs' first means hold: "first 500 episodes", "first 380 episodes"."""
  return figures.window("first", FIRST, [r["episodes"] for r in result["seeds"]])


def markdown(result: dict) -> str:
  """summary.md: one row per setting, means over seeds with 95% t-intervals."""
  last = last_window(result)
  greedy = f"greedy, {result['config']['greedy_episodes']:,} episodes"
  lines = [f"| setting | seeds | {last} | {greedy} | hand-coded | last / hand-coded | "
           "Welch p vs hand-coded |", "|---|---|---|---|---|---|---|"]
  pm = statistics.format_interval
  for r in result["summary"]:
    lines.append(f"| {r['label']} | {r['seeds']} | {pm(r['final_mean'], r['final_ci95'])} | "
                 f"{pm(r['greedy_mean'], r['greedy_ci95'])} | {pm(r['hand_mean'], r['hand_ci95'])} | "
                 f"{pm(r['final_over_hand_mean'], r['final_over_hand_ci95'], '')} | "
                 f"{statistics.format_p(r['p_value'])} |")
  hours = result["config"]["hours"]
  shared = f"Every run: {result['shared']}. " if result["shared"] else ""
  lines += ["", f"{shared}Means over seeds with 95% t-intervals; {hours:g} simulated hours per "
            f"run. Welch's two-sided t-test of the means of the {last} against hand-coded's, "
            "per seed on the same starts."]
  return "\n".join(lines) + "\n"


def _aligned(header: dict, rows) -> list:
  """Text lines of a table: `header` maps each column's title to its least width (a longer
  cell widens its whole column; the first column left-aligned, the rest right-aligned);
  `rows` are lists of cell strings."""
  rows = [list(cells) for cells in rows]
  widths = [max([width, len(title), *(len(cells[k]) for cells in rows)])
            for k, (title, width) in enumerate(header.items())]

  def line(cells):
    return " ".join(c.ljust(w) if k == 0 else c.rjust(w)
                    for k, (c, w) in enumerate(zip(cells, widths)))

  return [line(list(header))] + [line(cells) for cells in rows]


def seeds_table(result: dict) -> str:
  """A plain-text table of every run: one line per setting and seed."""
  header = {"setting": 28, "seed": 4, "episodes": 8, first_window(result): 9,
            last_window(result): 7, "greedy": 15, "hand": 6, "x hand": 6, "hold": 5,
            "cycles/s": 8, "compile s": 9}
  return "\n".join(_aligned(header, (
      [r["label"], f"{r['seed_index']:d}", f"{r['episodes']:d}", f"{r['first_500_mean_s']:.2f}",
       f"{r['final_mean_s']:.2f}", f"{r['greedy_mean_s']:7.2f} ± {r['greedy_ci95_s']:5.2f}",
       f"{r['hand_mean_s']:.2f}", f"{r['final_over_hand']:.2f}", f"{r['hold_fraction']:.0%}",
       f"{r['cycles_per_s']:,.0f}", f"{r['compile_s']:.1f}"]
      for r in result["seeds"])))


def table(result: dict) -> str:
  """A plain-text table of the settings: means over seeds with 95% intervals."""
  header = {"setting": 28, "seeds": 5, last_window(result): 15, "greedy": 15, "x hand": 13,
            "p": 8}
  pm = statistics.format_interval
  lines = _aligned(header, (
      [r["label"], f"{r['seeds']:d}", pm(r["final_mean"], r["final_ci95"]),
       pm(r["greedy_mean"], r["greedy_ci95"]),
       pm(r["final_over_hand_mean"], r["final_over_hand_ci95"], ""),
       statistics.format_p(r["p_value"])]
      for r in result["summary"]))
  bench = "; ".join(f"{result['games'][t]}: " + ", ".join(
      f"{POLICIES.label(p)} {b['mean_s']:.2f} s" for p, b in by_policy.items())
      for t, by_policy in result["benchmarks"].items())
  return "\n".join(lines + [f"benchmarks (mean over seeds): {bench}"])


def _curve(folder: pathlib.Path, episodes: int) -> list:
  """A finished run's curve rows, which must be as many as its summary.json's episodes."""
  rows = curve.read(folder / "curve.csv")
  if len(rows) != episodes:
    raise ValueError(f"{folder / 'curve.csv'} is damaged: it has {len(rows)} rows, "
                     f"{folder / 'summary.json'} {episodes} episodes (delete {folder} and run "
                     "the sweep again to remake the run)")
  return rows


def plot(config, rows: dict, result: dict, path, title=None) -> None:
  """Each setting's mean curve over seeds with its 95% band; the benchmarks as lines.

  `rows` holds each setting's curves, one list of rows per seed.  The legend sits below the
  axes, clear of the curves, and names each setting by its label."""
  import matplotlib
  matplotlib.use("Agg")
  import matplotlib.pyplot as plt
  grid = np.linspace(0, config.hours, GRID_POINTS)
  # A short run gets a shorter window, so that its curve still has a fifth of its episodes.
  window = max(1, min(config.smooth, min(len(r) for runs in rows.values() for r in runs) // 5))
  labels = {r["setting"]: r["label"] for r in result["summary"]}
  fig, ax = plt.subplots(figsize=(7.5, 4.8))
  for name, runs in rows.items():
    mean, half = statistics.band([curves.smoothed(r, window, grid) for r in runs], grid)
    (line,) = ax.plot(grid, mean, linewidth=1.2, label=labels[name])
    if config.seeds > 1:
      ax.fill_between(grid, mean - half, mean + half, color=line.get_color(), alpha=0.2,
                      linewidth=0)
  styles = itertools.cycle((":", "--", "-.", (0, (1, 3))))
  many = len(result["benchmarks"]) > 1
  for task, by_policy in result["benchmarks"].items():
    for policy, b in by_policy.items():
      game = f", {result['games'][task]}" if many else ""
      ax.axhline(b["mean_s"], color="grey", linestyle=next(styles), linewidth=1,
                 label=f"{POLICIES.label(policy)}{game}: {b['mean_s']:.1f} s")
  ax.set_xlabel("training time (simulated hours)")
  ax.set_xlim(0, config.hours)
  ax.set_ylabel(f"episode length (s), mean of the last {window:,} episodes")
  ax.set_title(title or default_title(config.seeds, result["shared"]), fontsize=10)
  ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=2, frameon=False)
  lines = [b["mean_s"] for by_policy in result["benchmarks"].values() for b in by_policy.values()]
  ax.set_ylim(0, max([ax.get_ylim()[1], *(1.05 * y for y in lines)]))    # no line on the frame
  figures.save(fig, path)
  plt.close(fig)


def default_title(seeds: int, shared: str) -> str:
  """A sweep's title: what its settings share, then what the curves and bands are."""
  over = (f"{seeds} seeds per setting: the mean and its 95% band" if seeds > 1 else
          "1 seed per setting")
  return f"{shared}\n{over}" if shared else over
