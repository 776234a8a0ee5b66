"""A run's folder: one run at a time, no leftovers, paths checked before any work, stopping on a signal.

A learning run (and Figure 7's folder) holds `LOCK` in its folder for as long as it runs,
with `fcntl.flock`, so a second run into the same folder refuses at once; the kernel
drops the lock when the process ends, however it ends, so a killed run never leaves a
stale one.
"""

import contextlib
import fcntl
import os
import pathlib
import signal
import tempfile

from keepaway_mj import atomic

LOCK = ".lock"


@contextlib.contextmanager
def locked(folder):
  """Holds `folder`'s run lock (creating the folder); ValueError if another process holds it.

  On entry the temporary files of killed writes are removed: nobody else is writing here.
  """
  folder = pathlib.Path(folder)
  with atomic.naming_a_full_disk(folder):
    folder.mkdir(parents=True, exist_ok=True)
    fd = os.open(folder / LOCK, os.O_RDWR | os.O_CREAT, 0o666)
  try:
    try:
      fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
      holder = os.pread(fd, 32, 0).decode(errors="replace").strip() or "another process"
      raise ValueError(f"{folder} is in use by another run (pid {holder}); wait for it to "
                       "finish or choose another folder") from None
    with atomic.naming_a_full_disk(folder):
      os.ftruncate(fd, 0)
      os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
    atomic.remove_leftovers(folder)
    yield folder
  finally:
    os.close(fd)      # closing drops the lock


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


class Stop:
  """Set by SIGINT or SIGTERM while `stopping_on_signals` is active: a run then finishes
  its episode, checkpoints and raises `Interrupted`."""

  def __init__(self):
    self.signal = None

  def __call__(self) -> bool:
    return self.signal is not None


class Interrupted(Exception):
  """A run stopped by a signal after checkpointing; `folder` resumes it."""

  def __init__(self, folder, episodes: int, signum: int):
    super().__init__(f"stopped by {signal.Signals(signum).name} after {episodes} episodes; "
                     f"checkpoint written in {folder}")
    self.folder, self.episodes, self.signum = str(folder), episodes, signum


@contextlib.contextmanager
def stopping_on_signals():
  """Yields a `Stop` that SIGINT and SIGTERM set, instead of killing the process.

  A second signal of either kind while one is pending stops at once (KeyboardInterrupt).
  """
  stop = Stop()

  def handler(signum, frame):
    if stop.signal is not None:
      raise KeyboardInterrupt
    stop.signal = signum

  previous = {s: signal.signal(s, handler) for s in (signal.SIGINT, signal.SIGTERM)}
  try:
    yield stop
  finally:
    for s, h in previous.items():
      signal.signal(s, h)
