"""Episodes of a benchmark policy recorded for the rerun viewer."""

import dataclasses
import subprocess
import sys
import warnings

from keepaway_mj import tasks
from keepaway_mj.configs import TaskConfig, option, policy_option
from keepaway_mj.experiments import benchmarks


@dataclasses.dataclass(frozen=True)
class ReplayConfig(TaskConfig):
  """Episodes of one benchmark policy, recorded into an .rrd file."""

  policy: str = policy_option()
  episodes: int = option(3, "episodes to record", positive=True)
  rerun: str = option("replay.rrd", "the .rrd file to write", path="file")
  spawn: bool = option(False, "also open the rerun viewer")


def open_viewer(path) -> None:
  """Opens the rerun viewer on a recording, where one can run."""
  try:
    subprocess.Popen([sys.executable, "-m", "rerun", str(path)])
  except OSError as e:
    warnings.warn(f"could not open the rerun viewer ({e}); open {path} by hand")


def record(config: ReplayConfig):
  """Plays the episodes into the .rrd file `config.rerun`; returns its path."""
  from keepaway_mj.views.rerun_view import RerunView, recording
  config.check()
  task = config.task()
  settings = tasks.load(seed=config.seed, **task).task.config
  with recording(config.rerun, f"replay-{config.policy}-{config.seed}") as rec:
    view = RerunView(rec, settings["keepers"], settings["takers"], settings["region"],
                     settings["vision"])
    benchmarks.evaluate(config.policy, config.episodes, config.seed, recorders=[view], **task)
  if config.spawn:
    open_viewer(config.rerun)
  return config.rerun
