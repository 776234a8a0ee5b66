"""Recorders for the runner: episode durations and the `.kwy`-style episode log."""

from keepaway_mj import atomic, params
from keepaway_mj.experiments.runner import Recorder


class Durations(Recorder):
  """Keeps every episode's end."""

  def __init__(self):
    self.ends = []

  def on_episode_end(self, runner, end):
    self.ends.append(end)


class KwyLog(Recorder):
  """A `.kwy`-style log: one line per episode with its start and end cycles.

  Columns: episode, start cycle, end cycle, duration (s), end reason.  The file is
  rewritten atomically every `flush_every` episodes and on `close`, so it is never
  left half-written.
  """

  HEADER = ("# keepaway-mj episode log (.kwy style); cycles are 100 ms and count from the "
            "start of the run\n# episode start_cycle end_cycle duration_s end_reason\n")

  def __init__(self, path, flush_every: int = 200):
    self.path, self.flush_every = path, flush_every
    self.lines = []

  def on_episode_end(self, runner, end):
    self.lines.append(f"{end.episode} {end.start_cycle} {end.end_cycle} "
                      f"{end.cycles * params.TIMING.cycle_s:.1f} {end.reason}\n")
    if len(self.lines) % self.flush_every == 0:
      self.close()

  def close(self) -> None:
    atomic.write_text(self.path, self.HEADER + "".join(self.lines))
