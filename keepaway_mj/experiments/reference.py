"""The framework's own learning run, and ours measured the same way.

The keepaway framework ships the log of one of its learning runs (`tools/example.kwy`:
SMDP Sarsa with its tiles, 3v2 on 20 m, in its server with 360° quantised vision), and
plots such logs with `tools/winsum`: the mean of a sliding window of 1,000 episodes
against the simulated hours played *since the first window ended*.  `winsum` measures
one of our curves that way, so our runs in the framework's setting can be set beside
its run.  `FRAMEWORK` holds the numbers of its log (13,749 episodes, 41.5 hours).
"""

import numpy as np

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
