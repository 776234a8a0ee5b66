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

`grid` makes the settings, `jobs` the runs and baselines, `engines` runs them and
`report` writes the summaries.
"""

import dataclasses
import pathlib

from keepaway_mj.configs import Config, option, seed_option
from keepaway_mj.experiments import benchmarks, engines, learning
from keepaway_mj.experiments.engines import ENGINES
from keepaway_mj.experiments.sweep import grid, jobs, report
from keepaway_mj.records import runs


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
    grid.settings(self.grid)


def run(config: RunsConfig, settings: dict | None = None, policies=("hand",), progress=None,
        title: str | None = None, engine=None) -> dict:
  """Runs the sweep (the grid's settings unless `settings` {name: settings} is given).

  Skips finished runs, resumes interrupted ones, then writes the summaries; returns
  sweep.json's content.  `progress.update(hours)` counts simulated training hours;
  `engine` (tests) replaces the one `config` names.
  """
  config.check()
  if settings is None:
    settings = grid.settings(config.grid)
  if "hand" not in policies:
    raise ValueError("the benchmarks must include the hand-coded policy ('hand')")
  planned = jobs.plan(config, settings, policies)       # every run's config checked before any work
  with runs.locked(config.out):       # one sweep per folder; its runs lock their own folders
    lost = play(config, planned, progress, engine)
    return report.summarize(config, settings, policies, planned, lost, title)


def play(config: RunsConfig, planned: dict, progress=None, engine=None) -> list:
  """Plays every job of `planned` not yet done in `config.out`, which the caller holds locked,
  on the engine `config` names (or `engine`); returns the jobs whose workers were lost.

  A finished job is skipped, and its hours go to `progress` first.
  """
  root = pathlib.Path(config.out)
  jobs.refuse_other_runs(root, planned)
  done = {key: job.hours for key, job in planned.items() if job.done(root)}
  if progress is not None:
    progress.update(sum(done.values()))
  todo = [(key, job) for key, job in planned.items() if key not in done]
  if not todo:
    return []
  _note(progress, "rehearsing each kind of job first")
  jobs.rehearse(todo)
  _note(progress, "")
  engine = engine or ENGINES[config.engine](root, config.workers, config.address)
  return engines.execute(todo, root, engine, progress, done)


def _note(progress, text: str) -> None:
  """Shows `text` beside a tqdm progress bar (other progress objects only count hours)."""
  if hasattr(progress, "set_postfix_str"):
    progress.set_postfix_str(text)
