"""Atomic file writes: write to a temporary file beside the target, then rename.

An interrupted run therefore never leaves a half-written result; what a kill leaves
is at most a temporary file, which `remove_leftovers` clears on the next start.  A full
disk likewise leaves the last complete file in place, and says so (`NoSpace`).
Files get the permissions the umask gives (0644 under the usual 022), as `open` would.
"""

import contextlib
import errno
import json
import math
import os
import pathlib
import tempfile

TMP_SUFFIX = ".tmp"
FULL = (errno.ENOSPC, errno.EDQUOT)


class NoSpace(OSError):
  """A write that found its disk (or quota) full; the files already there are intact."""


@contextlib.contextmanager
def naming_a_full_disk(folder):
  """Turns a "no space left" OSError in the block into `NoSpace`, one line naming `folder`."""
  try:
    yield
  except NoSpace:
    raise
  except OSError as e:
    if e.errno not in FULL:
      raise
    raise NoSpace(f"no space left on the device to write in {folder}; the files written before "
                  "are kept (a learning run keeps its last checkpoint): free some space and run "
                  "the command again") from None


def _umask() -> int:
  """The process's umask, read without changing it where Linux shows it (threads may write)."""
  try:
    with open("/proc/self/status") as f:
      for line in f:
        if line.startswith("Umask:"):
          return int(line.split()[1], 8)
  except OSError:
    pass
  mask = os.umask(0o022)      # elsewhere the only way to read it is to set it
  os.umask(mask)
  return mask


@contextlib.contextmanager
def replacing(path, mode="w"):
  """Opens a temporary file that replaces `path` only when the block finishes cleanly."""
  path = pathlib.Path(path)
  with naming_a_full_disk(path.parent):
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=TMP_SUFFIX)
    try:
      os.fchmod(fd, 0o666 & ~_umask())      # mkstemp makes 0600
      with os.fdopen(fd, mode) as f:
        yield f
      os.replace(tmp, path)
    except BaseException:
      os.unlink(tmp)
      raise


def remove_leftovers(folder) -> list:
  """Deletes the temporary files killed writes left in `folder`; returns their names.

  Only for a folder no other process is writing (hold its run lock).
  """
  folder = pathlib.Path(folder)
  if not folder.is_dir():
    return []
  gone = []
  for p in folder.glob(f".*{TMP_SUFFIX}"):
    if p.is_file():
      p.unlink()
      gone.append(p.name)
  return sorted(gone)


def strict(data):
  """`data` with every non-finite float as None: strict JSON has no Infinity or NaN."""
  if isinstance(data, float) and not math.isfinite(data):
    return None
  if isinstance(data, dict):
    return {k: strict(v) for k, v in data.items()}
  if isinstance(data, (list, tuple)):
    return [strict(v) for v in data]
  return data


def write_text(path, text: str) -> None:
  with replacing(path) as f:
    f.write(text)


def write_json(path, data) -> None:
  """Writes strict JSON (an unlimited time limit, say, becomes null)."""
  with replacing(path) as f:
    json.dump(strict(data), f, indent=2, allow_nan=False)
    f.write("\n")


def save_figure(figure, path, **kwargs) -> None:
  """Saves a matplotlib figure as PNG, atomically."""
  with replacing(path, "wb") as f:
    figure.savefig(f, format="png", **kwargs)
