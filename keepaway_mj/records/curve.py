"""The learning curve, `curve.csv`: one row per episode, with the checksum that ties it to its checkpoint.

Columns: episode, the simulated hours at its end, its duration (s) and its end reason.
"""

import csv
import hashlib
import io

from keepaway_mj import params

FIELDS = ("episode", "sim_hours", "duration_s", "end_reason")
CYCLES_PER_HOUR = round(3600 / params.TIMING.cycle_s)


def row(end) -> tuple:
  """The curve's row for one `EpisodeEnd`."""
  return (end.episode, round(end.end_cycle / CYCLES_PER_HOUR, 6), round(end.duration_s, 1),
          end.reason)


def text(rows) -> str:
  """The curve's file content for `rows`."""
  out = io.StringIO()
  writer = csv.writer(out, lineterminator="\n")
  writer.writerow(FIELDS)
  writer.writerows(rows)
  return out.getvalue()


def read(path) -> list:
  """The rows of the curve at `path`; ValueError if it is missing or is not a curve."""
  try:
    with open(path, newline="") as f:
      return parse(f.read(), path)
  except FileNotFoundError:
    raise ValueError(f"{path} is missing") from None


def parse(content: str, path="curve.csv") -> list:
  """The rows of a curve's file content; ValueError naming `path` if it is not a curve."""
  rows = list(csv.reader(io.StringIO(content)))
  if not rows or tuple(rows[0]) != FIELDS:
    raise ValueError(f"{path} is not a learning curve (header {rows[:1]})")
  try:
    return [(int(e), float(h), float(d), r) for e, h, d, r in rows[1:]]
  except ValueError:
    raise ValueError(f"{path} has a malformed row") from None


def digest(content: str) -> str:
  """A curve's checksum, kept in the checkpoint to recognise the curve it goes with."""
  return hashlib.sha256(content.encode()).hexdigest()
