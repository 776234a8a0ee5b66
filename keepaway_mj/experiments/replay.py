"""Episodes of a benchmark policy recorded for the rerun viewer."""

import subprocess
import sys
import warnings

from keepaway_mj import tasks
from keepaway_mj.experiments import benchmarks


def open_viewer(path) -> None:
  """Opens the rerun viewer on a recording, where one can run."""
  try:
    subprocess.Popen([sys.executable, "-m", "rerun", str(path)])
  except OSError as e:
    warnings.warn(f"could not open the rerun viewer ({e}); open {path} by hand")


def record(policy: str, episodes: int, seed: int, path, spawn: bool = False, **task):
  """Plays `episodes` episodes of `policy` into the .rrd file `path`; optionally opens a viewer."""
  from keepaway_mj.views.rerun_view import RerunView, recording
  config = tasks.load(seed=seed, **task).task.config
  with recording(path, f"replay-{policy}-{seed}") as rec:
    view = RerunView(rec, config["keepers"], config["takers"], config["region"], config["vision"])
    benchmarks.evaluate(policy, episodes, seed, recorders=[view], **task)
  if spawn:
    open_viewer(path)
  return path
