"""Episodes of a benchmark policy recorded for the rerun viewer, and as a video if asked."""

import contextlib
import dataclasses
import subprocess
import sys
import warnings

from keepaway_mj.configs import TaskConfig, option, policy_option
from keepaway_mj.experiments import benchmarks


@dataclasses.dataclass(frozen=True)
class ReplayConfig(TaskConfig):
  """Episodes of one benchmark policy, recorded into an .rrd file."""

  policy: str = policy_option()
  episodes: int = option(3, "episodes to record", positive=True)
  rerun: str = option("replay.rrd", "the .rrd file to write", path="file")
  spawn: bool = option(False, "also open the rerun viewer")
  video: str | None = option(None, "also write the episodes as a video, a frame a cycle from "
                             "the overhead camera: .gif, or .mp4 with the video extra; needs "
                             "MUJOCO_GL=egl or osmesa", metavar="OUT.gif")


def open_viewer(path) -> None:
  """Opens the rerun viewer on a recording, where one can run."""
  try:
    subprocess.Popen([sys.executable, "-m", "rerun", str(path)])
  except OSError as e:
    warnings.warn(f"could not open the rerun viewer ({e}); open {path} by hand")


def record(config: ReplayConfig):
  """Plays the episodes into the .rrd file `config.rerun` (and `config.video`); returns its path."""
  from keepaway_mj.views import frames
  from keepaway_mj.views.rerun_view import RerunView, recording
  config.check()
  if config.video is not None:
    frames.check_video_path(config.video)
    frames.check_renderer()           # before any play, not after it
  with contextlib.ExitStack() as stack:
    rec = stack.enter_context(recording(config.rerun, f"replay-{config.policy}-{config.seed}"))
    views = [RerunView(rec, config.keepers, config.takers, config.region, config.vision)]
    if config.video is not None:
      video = frames.VideoRecorder(stack.enter_context(frames.video_file(config.video)))
      stack.callback(video.close)
      views.append(video)
    benchmarks.evaluate(config.policy, config.episodes, config.seed, config.game(),
                        recorders=views)
  if config.spawn:
    open_viewer(config.rerun)
  return config.rerun
