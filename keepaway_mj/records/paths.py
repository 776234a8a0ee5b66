"""Paths checked before any work: a results folder that can be made, a file that can be written.

The configs' `path=` fields (`keepaway_mj.configs.option`) and the runs' folders are
checked here, so a bad path stops a run at its start, not after hours of play.
"""

import os
import pathlib
import tempfile

from keepaway_mj import atomic


def _can_write_in(folder: pathlib.Path, name: str, what: str) -> None:
  """ValueError unless a file can be made in the existing `folder`, found by trying: the
  permission bits do not tell for /proc, /sys, or root."""
  try:
    fd, probe = tempfile.mkstemp(dir=folder, prefix=".probe.", suffix=atomic.TMP_SUFFIX)
  except OSError as e:
    raise ValueError(f"{name} {what}: cannot write in {folder} ({e.strerror})") from None
  os.close(fd)
  os.unlink(probe)


def _writable_dir(folder: pathlib.Path, name: str, what: str) -> None:
  """`folder` (which may not exist yet) can be created or written to."""
  probe = folder
  while not probe.exists():
    if probe.is_symlink():
      raise ValueError(f"{name} {what} lies under a broken link ({probe})")
    probe = probe.parent
  if not probe.is_dir():
    raise ValueError(f"{name} {what}: {probe} is a file, not a folder")
  _can_write_in(probe, name, what)


def check_folder(path, name: str = "--out") -> None:
  """ValueError unless `path` is a folder, or can be made one (missing parents are created)."""
  path = pathlib.Path(path)
  if path.exists() and not path.is_dir():
    raise ValueError(f"{name} {path} is a file, not a folder")
  parts = path.parts
  for i in range(1, len(parts)):
    # "a/../b" with no folder a: making the missing parents would make a, and leave it.
    if parts[i] == ".." and not pathlib.Path(*parts[:i]).is_dir():
      raise ValueError(f"{name} {path}: {pathlib.Path(*parts[:i])} is not a folder, so '..' "
                       f"after it leads nowhere; give the path without it "
                       f"({os.path.normpath(path)})")
  _writable_dir(path, name, str(path))


def check_file(path, name: str = "--rerun") -> None:
  """ValueError unless a file can be written at `path`: its folder exists and is writable."""
  path = pathlib.Path(path)
  if path.is_dir():
    raise ValueError(f"{name} {path} is a folder, not a file")
  if not path.parent.is_dir():
    raise ValueError(f"{name} {path}: its folder {path.parent} does not exist")
  if path.exists() and not os.access(path, os.W_OK):
    raise ValueError(f"{name} {path}: cannot write there")
  _can_write_in(path.parent, name, str(path))
