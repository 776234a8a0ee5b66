"""Episodes of a benchmark policy recorded for the rerun viewer."""

import pathlib
import subprocess
import sys
import warnings

import rerun as rr

from keepaway_mj import tasks
from keepaway_mj.experiments import benchmarks


def record(policy: str, episodes: int, seed: int, path, spawn: bool = False, **task) -> pathlib.Path:
  """Plays `episodes` episodes of `policy` into the .rrd file `path`; optionally opens a viewer."""
  from keepaway_mj.views.rerun_view import RerunView
  path = pathlib.Path(path)
  if path.suffix != ".rrd":
    raise ValueError(f"the rerun recording must be an .rrd file, got {str(path)!r}")
  path.parent.mkdir(parents=True, exist_ok=True)
  config = tasks.load(seed=seed, **task).task.config
  recording = rr.RecordingStream("keepaway_mj", recording_id=f"replay-{policy}-{seed}")
  # Written beside the target and renamed at the end, so a broken run leaves no half file.
  partial = path.with_name(f".{path.name}.partial")
  recording.save(partial)
  view = RerunView(recording, config["keepers"], config["takers"], config["region"],
                   config["vision"])
  benchmarks.evaluate(policy, episodes, seed, recorders=[view], **task)
  recording.disconnect()
  partial.replace(path)
  if spawn:
    try:
      subprocess.Popen([sys.executable, "-m", "rerun", str(path)])
    except OSError as e:
      warnings.warn(f"could not open the rerun viewer ({e}); open {path} by hand")
  return path
