"""A sweep's jobs: its learning runs and their hand-coded baselines, planned, checked and rehearsed.

Each job tells the engines (`keepaway_mj.experiments.engines`) what they need to know
of it: its folder, its simulated hours, the file that marks a state to resume from.
"""

import dataclasses
import pathlib
import tempfile

from keepaway_mj import atomic, seeding
from keepaway_mj.experiments import benchmarks, engines, greedy, learning
from keepaway_mj.experiments.sweep import grid
from keepaway_mj.play.game import Game
from keepaway_mj.records import checkpoint
from keepaway_mj.skills import taker

REHEARSAL_HOURS = 0.005      # 180 cycles: a few episodes, their decisions and a checkpoint


def game_name(game: Game) -> str:
  """A game's folder name: `3v2_20m_full` (`_paper-2001` added for other takers)."""
  name = f"{game.keepers}v{game.takers}_{game.region:g}m_{game.vision}"
  strategy = game.takers_strategy
  return name if strategy == taker.DEFAULT else f"{name}_{strategy}"


@dataclasses.dataclass(frozen=True)
class LearnJob(engines.Job):
  """A learning run, resumed from its checkpoint if it has one, then its greedy evaluation."""

  folder: str
  config: learning.LearnConfig
  greedy_episodes: int
  snapshot = "checkpoint.npz"
  # The curve before the checkpoint (a resume trims a longer curve), the summaries last.
  last_files = ("checkpoint.npz", "summary.json")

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
    """A moment of this run and of its greedy evaluation (see `rehearse`)."""
    config = dataclasses.replace(self.config, hours=REHEARSAL_HOURS)
    dataclasses.replace(self, config=config, greedy_episodes=1)(folder)

  def __call__(self, folder, progress=None) -> None:
    folder = pathlib.Path(folder)
    learning.run(self.config, folder, resume=(folder / "checkpoint.npz").exists(),
                 progress=progress)
    greedy.evaluate(folder, self.greedy_episodes, seeding.derive(self.config.seed, "greedy"),
                    out=folder / "greedy")

  def resumes_from(self, folder) -> int:
    return checkpoint.episodes(pathlib.Path(folder) / "checkpoint.npz")


@dataclasses.dataclass(frozen=True)
class BenchmarkJob(engines.Job):
  """One benchmark policy on one seed's starts of one game."""

  folder: str
  policy: str
  episodes: int
  seed: int
  game: Game

  def done(self, root) -> bool:
    return (pathlib.Path(root) / self.folder / "summary.json").exists()

  def rehearsal(self) -> str:
    return repr((self.policy, self.game))

  def rehearse(self, folder) -> None:
    dataclasses.replace(self, episodes=1)(folder)

  def __call__(self, folder, progress=None) -> None:
    ends = benchmarks.evaluate(self.policy, self.episodes, self.seed, self.game)
    atomic.write_json(pathlib.Path(folder) / "summary.json", benchmarks.summarize(ends))


def plan(config, settings: dict, policies=("hand",)) -> dict:
  """The jobs of a sweep (`RunsConfig` `config`) by folder: every setting × seed, then every
  game × policy × seed."""
  jobs = {}
  for name, s in settings.items():
    for k in range(config.seeds):
      c = learning.LearnConfig(**s, hours=config.hours, seed=grid.run_seed(config.seed, k))
      if k == 0:      # the learner checks its own settings (alpha's range, say)
        c.check()
      jobs[f"{name}/seed_{k}"] = LearnJob(f"{name}/seed_{k}", c, config.greedy_episodes)
  for game in _games(jobs):
    for policy in policies:
      for k in range(config.seeds):
        folder = f"benchmarks/{game_name(game)}/{policy}/seed_{k}"
        jobs[folder] = BenchmarkJob(folder, policy, config.bench_episodes,
                                    grid.run_seed(config.seed, k), game)
  return jobs


def _games(jobs: dict) -> list:
  """The distinct games of the learning jobs, in order: each needs its hand-coded baseline."""
  found = []
  for job in jobs.values():
    if isinstance(job, LearnJob) and job.config.game() not in found:
      found.append(job.config.game())
  return found


def refuse_other_runs(root: pathlib.Path, jobs: dict) -> None:
  """ValueError if a run's folder holds a checkpoint of other settings, before any work."""
  for job in jobs.values():
    saved = root / job.folder / "checkpoint.npz"
    if isinstance(job, LearnJob) and saved.exists() and learning.config_from_checkpoint(
        learning.load_checkpoint(saved)) != job.config:
      raise ValueError(f"{root / job.folder} holds a run with other settings; remove it or "
                       "choose another --out")


def rehearse(todo) -> list:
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
