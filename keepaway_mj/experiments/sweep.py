"""Sweeps: learning runs over a grid of `learn` settings × seeds, with statistics over seeds.

  python train.py sweep --grid alpha=0.0625,0.125 --grid learner=q,sarsa --seeds 5 \
      --hours 15 --out results/sweep [--engine local|ray] [--workers N] [--address ADDR]

Every combination of the grid's values is a setting, named from its values
(`alpha_0.125-learner_q`).  Each setting runs once per seed: the k-th seed is
`seeding.derive(seed, "sweep", k)` for every setting (common random numbers), and each run
is exactly a `learn` run in `SETTING/seed_K/`, followed by a greedy evaluation of its
final policy in `SETTING/seed_K/greedy/`.  The benchmark policies (hand-coded) play each
seed's starts in each task the grid visits (`benchmarks/TASK/POLICY/seed_K/`), so every
comparison with hand-coded is paired by seed.  A finished run is skipped and an
interrupted one resumes from its checkpoint, so re-running the same command finishes an
interrupted sweep.  Then the sweep writes, over seeds:

  summary.csv, summary.md  one row per setting: the mean of the last 1,000 episodes, the
                           greedy mean and the ratio to hand-coded, each with its 95%
                           t-interval, and Welch's t-test against hand-coded
  seeds.csv                one row per run
  curves.png               each setting's mean curve with its 95% band, against hours
  sweep.json               all of the above and the runs that lost their worker
"""

import csv
import dataclasses
import io
import itertools
import json
import math
import pathlib
import reprlib
import tempfile
import typing

import numpy as np

from keepaway_mj import atomic, seeding
from keepaway_mj.configs import Config, option, seed_option
from keepaway_mj.decisions.policies import POLICIES
from keepaway_mj.experiments import benchmarks, engines, learning, runs, statistics
from keepaway_mj.experiments.engines import ENGINES
from keepaway_mj.skills import taker

LEARN_FIELDS = {f.name: f for f in dataclasses.fields(learning.LearnConfig)}
OWN_FLAGS = {"seed": "--seeds and --seed", "hours": "--hours"}    # set for the whole sweep
GRID_POINTS = 301       # the common simulated-hours grid of the curves


@dataclasses.dataclass(frozen=True)
class RunsConfig(Config):
  """How many seeds, how long, where, and on which engine: what every sweep needs."""

  seeds: int = option(3, "seeds per setting, the same seeds for every setting", positive=True)
  seed: int = seed_option()
  hours: float = option(learning.LearnConfig.hours, "simulated hours per run", positive=True)
  out: str = option("results/sweep", "the results folder", path="folder")
  engine: str = option("local", "where the runs run", choices=ENGINES)
  workers: int | None = option(None, "runs at a time (default: the cores; for ray, the CPUs "
                               "of the local Ray it starts)", positive=True)
  address: str | None = option(None, "the Ray cluster to join (auto: the one `ray start` made "
                               "here); default: start a local Ray", metavar="ADDR")
  bench_episodes: int = option(benchmarks.BenchmarksConfig.episodes,
                               "episodes of each benchmark policy per seed", positive=True)
  greedy_episodes: int = option(300, "greedy episodes of each run's final policy", positive=True)
  smooth: int = option(500, "episodes in each curve's moving average", positive=True)

  def check(self) -> None:
    super().check()
    learning.check_hours(self.hours)
    if self.address is not None and self.engine != "ray":
      raise ValueError("address is for the ray engine (--engine ray)")


@dataclasses.dataclass(frozen=True)
class SweepConfig(RunsConfig):
  """A sweep: every combination of the grid's values, each over the same seeds."""

  grid: tuple[str, ...] = option((), "a learn setting and its values, SETTING=V1,V2,...; "
                                 "repeat for more settings; A+B=a1+b1,a2+b2 varies A and B "
                                 "together", metavar="SETTING=VALUES")

  def check(self) -> None:
    super().check()
    grid_settings(self.grid)


def parse_grid(items) -> list:
  """The grid's axes from "SETTING=V1,V2" items: a list of [{setting: value}, ...], one per item.

  Settings joined by "+" vary together: "learner+tilings=q+2001,sarsa+2005" is one axis
  of two points.  Each value is of its LearnConfig field's type.
  """
  axes, seen = [], set()
  for item in items:
    key, sep, values = item.partition("=")
    keys = [k.strip().replace("-", "_") for k in key.split("+")]
    if not sep or not all(keys) or not values.strip():
      raise ValueError(f"grid item {item!r} is not SETTING=VALUE[,VALUE...]")
    for k in keys:
      if k in OWN_FLAGS:
        raise ValueError(f"grid: {k} is set for the whole sweep by {OWN_FLAGS[k]}")
      if k not in LEARN_FIELDS:
        known = ", ".join(f for f in LEARN_FIELDS if f not in OWN_FLAGS)
        raise ValueError(f"grid: unknown learn setting {k!r}; known: {known}")
      if k in seen:
        raise ValueError(f"grid: {k} is given twice")
      seen.add(k)
    points = []
    for point in values.split(","):
      parts = point.split("+")
      if len(parts) != len(keys):
        raise ValueError(f"grid: {point!r} needs {len(keys)} values joined by + for {key}")
      points.append({k: _value(LEARN_FIELDS[k], v.strip()) for k, v in zip(keys, parts)})
    if len({tuple(p.values()) for p in points}) != len(points):
      raise ValueError(f"grid: {key} repeats a value in {values!r}")
    axes.append(points)
  return axes


def _value(field: dataclasses.Field, text: str):
  kind = next((t for t in typing.get_args(field.type) if t is not type(None)), field.type)
  try:
    return kind(text)
  except ValueError:
    raise ValueError(f"grid: {field.name} takes {kind.__name__} values, got {text!r}") from None


def _text(value) -> str:
  return format(value, ".12g") if isinstance(value, float) else str(value)


def setting_name(settings: dict) -> str:
  """A setting's folder name from its values: `alpha_0.125-learner_q` ("base" if none)."""
  return "-".join(f"{k}_{_text(v)}" for k, v in settings.items()) or "base"


def grid_settings(items) -> dict:
  """Every combination of the grid's values, {name: settings}, in the grid's order."""
  combos = [{k: v for point in points for k, v in point.items()}
            for points in itertools.product(*parse_grid(items))]
  return {setting_name(s): s for s in combos}


def run_seed(seed: int, k: int) -> int:
  """The k-th seed of a sweep under the user's `seed`, the same for every setting."""
  return seeding.derive(seed, "sweep", k)


def opponents(config: learning.LearnConfig) -> dict:
  """The task and the takers' strategy a run plays: what its hand-coded baseline must share."""
  return {**config.task(), "takers_strategy": config.takers_strategy}


def task_name(task: dict) -> str:
  """A task's folder name: `3v2_20m_full` (`_paper-2001` added for other takers)."""
  name = f"{task['keepers']}v{task['takers']}_{task['region']:g}m_{task['vision']}"
  strategy = task.get("takers_strategy", taker.DEFAULT)
  return name if strategy == taker.DEFAULT else f"{name}_{strategy}"


@dataclasses.dataclass(frozen=True)
class LearnJob:
  """A learning run, resumed from its checkpoint if it has one, then its greedy evaluation."""

  folder: str
  config: learning.LearnConfig
  greedy_episodes: int

  @property
  def hours(self) -> float:
    return self.config.hours

  def done(self, root) -> bool:
    folder = pathlib.Path(root) / self.folder
    return (folder / "summary.json").exists() and (folder / "greedy" / "summary.json").exists()

  def rehearsal(self) -> str:
    """What `rehearse` plays: the same for every seed and length of one setting."""
    return repr(dataclasses.replace(self.config, hours=REHEARSAL_HOURS, seed=0))

  def rehearse(self, folder) -> None:
    """A moment of this run and of its greedy evaluation (see `_rehearse`)."""
    config = dataclasses.replace(self.config, hours=REHEARSAL_HOURS)
    dataclasses.replace(self, config=config, greedy_episodes=1)(folder)

  def __call__(self, folder, progress=None) -> None:
    folder = pathlib.Path(folder)
    learning.run(self.config, folder, resume=(folder / "checkpoint.npz").exists(),
                 progress=progress)
    learning.evaluate(folder, self.greedy_episodes, seeding.derive(self.config.seed, "greedy"),
                      out=folder / "greedy")


@dataclasses.dataclass(frozen=True)
class BenchmarkJob:
  """One benchmark policy on one seed's starts of one task."""

  folder: str
  policy: str
  episodes: int
  seed: int
  task: tuple        # the (name, value) pairs of `opponents`
  hours = 0.0        # not counted in the sweep's hours

  def done(self, root) -> bool:
    return (pathlib.Path(root) / self.folder / "summary.json").exists()

  def rehearsal(self) -> str:
    return repr((self.policy, self.task))

  def rehearse(self, folder) -> None:
    dataclasses.replace(self, episodes=1)(folder)

  def __call__(self, folder, progress=None) -> None:
    ends = benchmarks.evaluate(self.policy, self.episodes, self.seed, **dict(self.task))
    atomic.write_json(pathlib.Path(folder) / "summary.json", benchmarks.summarize(ends))


def plan(config: RunsConfig, settings: dict, policies=("hand",)) -> dict:
  """The sweep's jobs by folder: every setting × seed, then every task × policy × seed."""
  jobs = {}
  for name, s in settings.items():
    for k in range(config.seeds):
      c = learning.LearnConfig(**s, hours=config.hours, seed=run_seed(config.seed, k))
      if k == 0:      # the learner checks its own settings (alpha's range, say)
        c.check()
      jobs[f"{name}/seed_{k}"] = LearnJob(f"{name}/seed_{k}", c, config.greedy_episodes)
  for task in _tasks(jobs):
    for policy in policies:
      for k in range(config.seeds):
        folder = f"benchmarks/{task_name(task)}/{policy}/seed_{k}"
        jobs[folder] = BenchmarkJob(folder, policy, config.bench_episodes,
                                    run_seed(config.seed, k), tuple(task.items()))
  return jobs


def _tasks(jobs: dict) -> list:
  """The distinct tasks of the learning jobs, in order."""
  found = []
  for job in jobs.values():
    if isinstance(job, LearnJob) and opponents(job.config) not in found:
      found.append(opponents(job.config))
  return found


def _refuse_other_runs(root: pathlib.Path, jobs: dict) -> None:
  """ValueError if a run's folder holds a checkpoint of other settings, before any work."""
  for job in jobs.values():
    checkpoint = root / job.folder / "checkpoint.npz"
    if isinstance(job, LearnJob) and checkpoint.exists() and learning.config_from_checkpoint(
        learning.load_checkpoint(checkpoint)) != job.config:
      raise ValueError(f"{root / job.folder} holds a run with other settings; remove it or "
                       "choose another --out")


def run(config: RunsConfig, settings: dict | None = None, policies=("hand",), progress=None,
        title: str | None = None, engine=None) -> dict:
  """Runs the sweep (the grid's settings unless `settings` {name: settings} is given).

  Skips finished runs, resumes interrupted ones, then writes the summaries; returns
  sweep.json's content.  `progress.update(hours)` counts simulated training hours;
  `engine` (tests) replaces the one `config` names.
  """
  config.check()
  if settings is None:
    settings = grid_settings(config.grid)
  if "hand" not in policies:
    raise ValueError("the benchmarks must include the hand-coded policy ('hand')")
  jobs = plan(config, settings, policies)       # every run's config checked before any work
  with runs.locked(config.out):       # one sweep per folder; its runs lock their own folders
    root = pathlib.Path(config.out)
    _refuse_other_runs(root, jobs)
    done = {key: job.hours for key, job in jobs.items() if job.done(root)}
    if progress is not None:
      progress.update(sum(done.values()))
    todo = [(key, job) for key, job in jobs.items() if key not in done]
    lost = []
    if todo:
      _note(progress, "rehearsing each kind of job first")
      _rehearse(todo)
      _note(progress, "")
      engine = engine or ENGINES[config.engine](root, config.workers, config.address)
      lost = engines.execute(todo, root, engine, progress, done)
    return summarize(config, settings, policies, jobs, lost, title)


def _note(progress, text: str) -> None:
  """Shows `text` beside a tqdm progress bar (other progress objects only count hours)."""
  if hasattr(progress, "set_postfix_str"):
    progress.set_postfix_str(text)


REHEARSAL_HOURS = 0.005      # 180 cycles: a few episodes, their decisions and a checkpoint


def _rehearse(todo) -> list:
  """Plays a moment of each kind of job in `todo` here, before any worker starts; returns the
  kinds it played.

  On a cold cache the kernels compile here, once, where their messages show beside the bar,
  rather than in every worker at once (each waiting for the cache's lock, `kernels`); the
  workers then only load them.  With the cache warm this costs about a second per kind.
  """
  kinds = {}
  for _, job in todo:
    kinds.setdefault(job.rehearsal(), job)
  with tempfile.TemporaryDirectory() as tmp:
    for i, job in enumerate(kinds.values()):
      job.rehearse(pathlib.Path(tmp) / str(i))
  return list(kinds)


# What the summaries read from each kind of job's summary.json, and what each must be:
# "positive" for a divisor; "or null" where one episode's interval is written as null.
RUN_SUMMARY = {"episodes": "count", "first_500_mean_s": "number", "final_mean_s": "number",
               "hold_fraction": "number", "cycles_per_s": "number"}
GREEDY_SUMMARY = {"mean_s": "number", "ci95_s": "number or null"}
BENCHMARK_SUMMARY = {"mean_s": "positive"}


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


def summarize(config: RunsConfig, settings: dict, policies, jobs: dict, lost=(),
              title=None) -> dict:
  """Reads every finished job's files and writes the sweep's summaries; returns sweep.json's."""
  root = pathlib.Path(config.out)
  bench = {}      # task name -> policy -> per-seed means
  for job in jobs.values():
    if isinstance(job, BenchmarkJob):
      bench.setdefault(task_name(dict(job.task)), {}).setdefault(job.policy, []).append(
          _read(root / job.folder / "summary.json", BENCHMARK_SUMMARY)["mean_s"])
  seeds, rows, curves = [], [], {}       # all read and checked before anything is written
  for name, s in settings.items():
    runs = []
    for k in range(config.seeds):
      job = jobs[f"{name}/seed_{k}"]
      r = _read(root / job.folder / "summary.json", RUN_SUMMARY)
      g = _read(root / job.folder / "greedy" / "summary.json", GREEDY_SUMMARY)
      curves.setdefault(name, []).append(_curve(root / job.folder, r["episodes"]))
      hand = bench[task_name(opponents(job.config))]["hand"][k]
      runs.append({"setting": name, "seed_index": k, "seed": job.config.seed,
                   "episodes": r["episodes"], "first_500_mean_s": r["first_500_mean_s"],
                   "final_mean_s": r["final_mean_s"], "greedy_mean_s": g["mean_s"],
                   "greedy_ci95_s": g["ci95_s"], "hand_mean_s": hand,
                   "final_over_hand": r["final_mean_s"] / hand,
                   "hold_fraction": r["hold_fraction"], "cycles_per_s": r["cycles_per_s"],
                   # runs finished before keepaway-mj reported it have none
                   "compile_s": r.get("compile_s", math.nan)})
    seeds += runs
    rows.append(_row(name, s, runs, jobs[f"{name}/seed_0"].config))
  result = {"config": dataclasses.asdict(config), "settings": settings,
            "benchmarks": {t: {p: dict(zip(("mean_s", "ci95_s"), statistics.mean_interval(v)),
                                       per_seed=v) for p, v in by_policy.items()}
                           for t, by_policy in bench.items()},
            "summary": rows, "seeds": seeds, "lost_workers": list(lost)}
  keys = list(dict.fromkeys(k for s in settings.values() for k in s))
  atomic.write_text(root / "summary.csv", _csv(rows, ["setting", *keys]))
  atomic.write_text(root / "seeds.csv", _csv(seeds, []))
  atomic.write_text(root / "summary.md", markdown(result))
  plot(config, curves, result, root / "curves.png", title)
  atomic.write_json(root / "sweep.json", result)
  return result


def _row(name: str, settings: dict, runs: list, config: learning.LearnConfig) -> dict:
  """One setting's statistics over its seeds."""
  final = [r["final_mean_s"] for r in runs]
  hand = [r["hand_mean_s"] for r in runs]
  row = {"setting": name, **settings, "seeds": len(runs), "window": config.window}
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


def markdown(result: dict) -> str:
  """summary.md: one row per setting, means over seeds with 95% t-intervals."""
  window = result["summary"][0]["window"] if result["summary"] else 0
  lines = [f"| setting | seeds | last {window:,} episodes | greedy | hand-coded | "
           "last / hand-coded | Welch p vs hand-coded |", "|---|---|---|---|---|---|---|"]
  pm = statistics.format_interval
  for r in result["summary"]:
    lines.append(f"| {r['setting']} | {r['seeds']} | {pm(r['final_mean'], r['final_ci95'])} | "
                 f"{pm(r['greedy_mean'], r['greedy_ci95'])} | {pm(r['hand_mean'], r['hand_ci95'])} | "
                 f"{pm(r['final_over_hand_mean'], r['final_over_hand_ci95'], '')} | "
                 f"{statistics.format_p(r['p_value'])} |")
  hours = result["config"]["hours"]
  lines += ["", f"Means over seeds with 95% t-intervals; {hours:g} simulated hours per run. "
            "Welch's two-sided t-test of the last-episodes means against hand-coded's, per seed "
            "on the same starts."]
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
  header = {"setting": 28, "seed": 4, "episodes": 8, "first 500": 9, "final": 7, "greedy": 15,
            "hand": 6, "x hand": 6, "hold": 5, "cycles/s": 8, "compile s": 9}
  return "\n".join(_aligned(header, (
      [r["setting"], f"{r['seed_index']:d}", f"{r['episodes']:d}", f"{r['first_500_mean_s']:.2f}",
       f"{r['final_mean_s']:.2f}", f"{r['greedy_mean_s']:7.2f} ± {r['greedy_ci95_s']:5.2f}",
       f"{r['hand_mean_s']:.2f}", f"{r['final_over_hand']:.2f}", f"{r['hold_fraction']:.0%}",
       f"{r['cycles_per_s']:,.0f}", f"{r['compile_s']:.1f}"]
      for r in result["seeds"])))


def table(result: dict) -> str:
  """A plain-text table of the settings: means over seeds with 95% intervals."""
  header = {"setting": 28, "seeds": 5, "final": 15, "greedy": 15, "x hand": 13, "p": 8}
  pm = statistics.format_interval
  lines = _aligned(header, (
      [r["setting"], f"{r['seeds']:d}", pm(r["final_mean"], r["final_ci95"]),
       pm(r["greedy_mean"], r["greedy_ci95"]),
       pm(r["final_over_hand_mean"], r["final_over_hand_ci95"], ""),
       statistics.format_p(r["p_value"])]
      for r in result["summary"]))
  bench = "; ".join(f"{t}: " + ", ".join(f"{POLICIES.label(p)} {b['mean_s']:.2f} s"
                                          for p, b in by_policy.items())
                    for t, by_policy in result["benchmarks"].items())
  return "\n".join(lines + [f"benchmarks (mean over seeds): {bench}"])


def smoothed(rows: list, window: int, grid: np.ndarray) -> np.ndarray:
  """A run's mean of the last `window` episodes, at each point of `grid` (hours; nan before)."""
  w = min(window, len(rows))
  if w == 0:
    return np.full(len(grid), math.nan)
  at, mean = learning.moving_average(rows, w)
  return np.where((grid >= at[0]) & (grid <= at[-1]), np.interp(grid, at, mean), math.nan)


def _curve(folder: pathlib.Path, episodes: int) -> list:
  """A finished run's curve rows, which must be as many as its summary.json's episodes."""
  rows = learning.read_curve(folder / "curve.csv")
  if len(rows) != episodes:
    raise ValueError(f"{folder / 'curve.csv'} is damaged: it has {len(rows)} rows, "
                     f"{folder / 'summary.json'} {episodes} episodes (delete {folder} and run "
                     "the sweep again to remake the run)")
  return rows


def plot(config: RunsConfig, rows: dict, result: dict, path, title=None) -> None:
  """Each setting's mean curve over seeds with its 95% band; the benchmarks as lines.

  `rows` holds each setting's curves, one list of rows per seed."""
  import matplotlib
  matplotlib.use("Agg")
  import matplotlib.pyplot as plt
  grid = np.linspace(0, config.hours, GRID_POINTS)
  # A short run gets a shorter window, so that its curve still has a fifth of its episodes.
  window = max(1, min(config.smooth, min(len(r) for runs in rows.values() for r in runs) // 5))
  fig, ax = plt.subplots(figsize=(7.5, 4.8))
  for name, runs in rows.items():
    mean, half = statistics.band([smoothed(r, window, grid) for r in runs], grid)
    (line,) = ax.plot(grid, mean, linewidth=1.2, label=name)
    if config.seeds > 1:
      ax.fill_between(grid, mean - half, mean + half, color=line.get_color(), alpha=0.2,
                      linewidth=0)
  styles = itertools.cycle((":", "--", "-.", (0, (1, 3))))
  many = len(result["benchmarks"]) > 1
  for task, by_policy in result["benchmarks"].items():
    for policy, b in by_policy.items():
      ax.axhline(b["mean_s"], color="grey", linestyle=next(styles), linewidth=1,
                 label=f"{POLICIES.label(policy)}{', ' + task if many else ''} ({b['mean_s']:.1f} s)")
  ax.set_xlabel("training time (simulated hours)")
  ax.set_xlim(0, config.hours)
  ax.set_ylabel(f"episode length (s), mean of the last {window} episodes")
  ax.set_title(title or f"{config.seeds} seeds per setting: mean and 95% band", fontsize=10)
  ax.legend(fontsize=7, loc="lower right", ncol=2)
  ax.set_ylim(bottom=0)
  fig.tight_layout()
  atomic.save_figure(fig, path, dpi=150)
  plt.close(fig)
