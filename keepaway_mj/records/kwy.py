"""The `.kwy` episode log: one line per episode, the soccer server's or ours.

Columns: episode, start cycle, end cycle, duration, end reason.  The server writes the
duration in cycles and the reason `t` (taken) or `o` (out); ours writes it in seconds
and the reason `taken`, `out` or `time`.  Cycles count from the start of the run.
"""

import math

from keepaway_mj import params
from keepaway_mj.tasks import coach

HEADER = ("# keepaway-mj episode log (.kwy style); cycles are 100 ms and count from the "
          "start of the run\n# episode start_cycle end_cycle duration_s end_reason\n")


def line(end) -> str:
  """Our line for one `EpisodeEnd`."""
  return (f"{end.episode} {end.start_cycle} {end.end_cycle} "
          f"{end.cycles * params.TIMING.cycle_s:.1f} {end.reason}\n")


SERVER_REASONS = {"t": "taken", "o": "out"}
CYCLES_PER_S = round(1 / params.TIMING.cycle_s)
MAX_CYCLE = 2**63 - 1        # the server's and our cycle counters are 64-bit
SHOWN = 80                   # characters of a bad line an error shows


class _Line:
  """One line of a `.kwy` log, for its errors: `path:n`, and the line shortened."""

  def __init__(self, path, n, line):
    self.where, self.text = f"{path}:{n}", line.strip()

  def error(self, why: str) -> ValueError:
    shown = repr(self.text[:SHOWN])
    if len(self.text) > SHOWN:
      shown += f"... ({len(self.text):,} characters)"
    return ValueError(f"{self.where} {why}: {shown}")


def rows(path):
  """The episode lines of a `.kwy` log as (episode, start cycle, end cycle, duration, reason),
  checked: all the server's (duration in cycles, reason t or o) or all ours (the same with the
  duration in s, reason taken, out or time), each duration within its start and end cycles."""
  ours = (*coach.END_REASONS[1:], "time")      # the coach's, and the task's time limit
  kind = None
  with open(path, encoding="utf-8") as f:
    try:
      for n, line in enumerate(f, 1):
        if "\0" in line:
          raise ValueError(f"{path}:{n} holds binary data: {path} is not a .kwy log")
        if not line.strip() or line.startswith("#"):
          continue
        at, fields = _Line(path, n, line), line.split()
        if len(fields) != 5 or fields[4] not in (*SERVER_REASONS, *ours):
          raise at.error("is not a .kwy episode line")
        try:
          episode, start, end, duration = (*map(int, fields[:3]), float(fields[3]))
        except ValueError:
          raise at.error("is not a .kwy episode line") from None
        server = fields[4] in SERVER_REASONS
        kind = server if kind is None else kind
        if server != kind:
          raise at.error("is a server line (duration in cycles) after lines of ours (in s); "
                         "a log holds one kind" if server else "is a line of ours (duration "
                         "in s) after the server's (in cycles); a log holds one kind")
        if not 0 <= start <= end <= MAX_CYCLE:
          raise at.error(f"has its cycles out of order or range ({start} to {end})")
        if not math.isfinite(duration):
          raise at.error(f"has a duration ({fields[3]}) that is not a finite number")
        # Ours is in seconds to 0.1 s, the cycle's length: a duration fits its cycles to half that.
        longest = end - start if server else (end - start) / CYCLES_PER_S + 0.05
        if not 0 <= duration <= longest:
          raise at.error(f"has a duration ({fields[3]}) that is not within its cycles "
                         f"{start} to {end}")
        yield episode, start, end, duration, fields[4]
    except UnicodeDecodeError as e:
      raise ValueError(f"{path} is not a .kwy log: it is not text ({e.reason})") from None


def read(path) -> tuple[list, list]:
  """(durations in s, end reasons) of a `.kwy` episode log, the server's or ours."""
  durations, reasons = [], []
  for *_, duration, reason in rows(path):
    if reason in SERVER_REASONS:
      durations.append(duration / CYCLES_PER_S)
      reasons.append(SERVER_REASONS[reason])
    else:
      durations.append(duration)
      reasons.append(reason)
  return durations, reasons
