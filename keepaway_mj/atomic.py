"""Atomic file writes: write to a temporary file beside the target, then rename.

An interrupted run therefore never leaves a half-written result.
"""

import contextlib
import json
import os
import pathlib
import tempfile


@contextlib.contextmanager
def replacing(path, mode="w"):
  """Opens a temporary file that replaces `path` only when the block finishes cleanly."""
  path = pathlib.Path(path)
  path.parent.mkdir(parents=True, exist_ok=True)
  fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
  try:
    with os.fdopen(fd, mode) as f:
      yield f
    os.replace(tmp, path)
  except BaseException:
    os.unlink(tmp)
    raise


def write_text(path, text: str) -> None:
  with replacing(path) as f:
    f.write(text)


def write_json(path, data) -> None:
  with replacing(path) as f:
    json.dump(data, f, indent=2)
    f.write("\n")


def save_figure(figure, path, **kwargs) -> None:
  """Saves a matplotlib figure as PNG, atomically."""
  with replacing(path, "wb") as f:
    figure.savefig(f, format="png", **kwargs)
