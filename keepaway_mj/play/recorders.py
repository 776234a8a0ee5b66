"""Recorders for the runner: episode durations, the `.kwy`-style episode log, the learning curve."""

from keepaway_mj import atomic
from keepaway_mj.play.runner import Recorder
from keepaway_mj.records import curve, kwy


class Durations(Recorder):
  """Keeps every episode's end."""

  def __init__(self):
    self.ends = []

  def on_episode_end(self, runner, end):
    self.ends.append(end)


class KwyLog(Recorder):
  """A `.kwy`-style log (`keepaway_mj.records.kwy`): one line per episode.

  The file is rewritten atomically every `flush_every` episodes and on `close`, so it is
  never left half-written.
  """

  def __init__(self, path, flush_every: int = 200):
    self.path, self.flush_every = path, flush_every
    self.lines = []

  def on_episode_end(self, runner, end):
    self.lines.append(kwy.line(end))
    if len(self.lines) % self.flush_every == 0:
      self.close()

  def close(self) -> None:
    atomic.write_text(self.path, kwy.HEADER + "".join(self.lines))


class Curve(Recorder):
  """The learning curve (`keepaway_mj.records.curve`): one row per episode."""

  def __init__(self, rows=None):
    self.rows = list(rows or [])

  def on_episode_end(self, runner, end):
    self.rows.append(curve.row(end))

  def csv(self) -> str:
    return curve.text(self.rows)
