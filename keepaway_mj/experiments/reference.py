"""The framework's own learning run, and ours measured the same way.

The keepaway framework ships the log of one of its learning runs (`tools/example.kwy`:
SMDP Sarsa with its tiles, 3v2 on 20 m, in its server with 360° quantised vision), and
plots such logs with `tools/winsum`: the mean of a sliding window of 1,000 episodes
against the simulated hours played *since the first window ended*.  `winsum` measures
one of our curves that way, so our runs in the framework's setting can be set beside
its run.  `FRAMEWORK` holds the numbers of its log (13,749 episodes, 41.5 hours).
"""

import math

import numpy as np

from keepaway_mj import params
from keepaway_mj.tasks import coach

WINDOW = 1000
HOURS = (0, 3, 6, 9, 12, 15)

# Measured on the framework's tools/example.kwy with `winsum` below: window means (s) at
# hours since the first window ended, the first episodes' mean, the share taken.
FRAMEWORK = {"window_s": {0: 7.02, 3: 8.75, 6: 9.70, 9: 10.03, 12: 11.21, 15: 11.41},
             "first_500_s": 6.44, "taken_first_1000": 0.17, "taken_15h": 0.08}


def window_end(durations_s, hours: float, window: int = WINDOW):
  """The index of the last episode of winsum's window at `hours` since the first window ended
  (0: the first window), or None past the curve's end."""
  d = np.asarray(durations_s, dtype=float)
  if len(d) < window:
    raise ValueError(f"a curve of {len(d)} episodes is shorter than the {window}-episode window")
  if hours <= 0:
    return window - 1
  ends = np.cumsum(d[window:]) / 3600.0      # hours after the first window, at each later episode
  last = window + int(np.searchsorted(ends, hours))
  return last if last < len(d) else None


def winsum(durations_s, window: int = WINDOW, hours=HOURS) -> dict:
  """{hours: mean duration of winsum's window there}, as the framework's winsum plots it;
  hours past the curve's end are left out."""
  d = np.asarray(durations_s, dtype=float)
  lasts = {h: window_end(d, h, window) for h in hours}
  return {h: float(d[last - window + 1:last + 1].mean()) for h, last in lasts.items()
          if last is not None}


def taken_share(reasons, durations_s, hours: float = 0.0, window: int = WINDOW) -> float:
  """The share of winsum's window at `hours` that ended taken (nan past the curve's end)."""
  last = window_end(durations_s, hours, window)
  if last is None:
    return float("nan")
  return float(np.mean(np.asarray(reasons)[last - window + 1:last + 1] == "taken"))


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


def kwy_rows(path):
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


def read_kwy(path) -> tuple[list, list]:
  """(durations in s, end reasons) of a `.kwy` episode log, the server's or ours."""
  durations, reasons = [], []
  for *_, duration, reason in kwy_rows(path):
    if reason in SERVER_REASONS:
      durations.append(duration / CYCLES_PER_S)
      reasons.append(SERVER_REASONS[reason])
    else:
      durations.append(duration)
      reasons.append(reason)
  return durations, reasons
