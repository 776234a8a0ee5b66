"""Greedy play of a learning run's saved policy: no exploration, no learning (the `evaluate` command)."""

import dataclasses
import pathlib

from keepaway_mj import atomic
from keepaway_mj.configs import Config, option, seed_option
from keepaway_mj.experiments import learning
from keepaway_mj.experiments.benchmarks import summarize
from keepaway_mj.play.recorders import Durations
from keepaway_mj.play.runner import Runner
from keepaway_mj.records import paths
from keepaway_mj.records.curve import CYCLES_PER_HOUR


@dataclasses.dataclass(frozen=True)
class EvaluateConfig(Config):
  """Greedy play of a saved policy, as the `evaluate` command runs it."""

  checkpoint: str = option(dataclasses.MISSING, "a learn run's folder", metavar="DIR")
  episodes: int = option(500, "greedy episodes", positive=True)
  seed: int = seed_option()
  out: str = option("results/evaluate", "the results folder", path="folder")
  rerun: str | None = option(None, "record the greedy episodes for rerun", metavar="OUT.rrd",
                             path="file")
  rerun_every: int = option(1, "record every N-th episode's play", positive=True)


def evaluate(checkpoint_dir, episodes: int, seed: int, out=None, progress=None,
             recorders=()) -> dict:
  """Greedy play (no exploration, no learning) of a saved policy; writes out/summary.json."""
  if out is not None:
    paths.check_folder(out)
  saved = learning.load_checkpoint(pathlib.Path(checkpoint_dir) / "checkpoint.npz")
  config = learning.config_from_checkpoint(saved)
  learner = learning.make_learner(config, learn=False)
  try:
    learner.load_state(saved)
  except (ValueError, TypeError) as e:
    raise ValueError(f"{checkpoint_dir}/checkpoint.npz does not fit its run: {e}") from None
  learner.action_counts[:] = 0
  game = config.game()
  durations = Durations()
  Runner(game.task(seed), game.team(learner), [durations, *recorders]).run(episodes, progress)
  result = summarize(durations.ends)
  result.update(hold_fraction=float(learner.action_counts[0] / max(learner.action_counts.sum(), 1)),
                checkpoint=str(checkpoint_dir), seed=seed, trained_hours=int(saved["cycles"]) /
                CYCLES_PER_HOUR)
  if out is not None:
    atomic.write_json(pathlib.Path(out) / "summary.json", result)
  return result
