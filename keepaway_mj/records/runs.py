"""A run's folder: one run at a time, no leftovers, stopping on a signal.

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
