"""Where a sweep's jobs run: processes on this machine (`local`) or a Ray cluster (`ray`).

A job (`Job`) is a picklable callable `job(folder, progress)` that writes everything it
makes into `folder` (`job.folder`, under the sweep's results folder) and calls
`progress.update(hours)` as it plays; the engines know only what it tells them: its files,
the one holding a state it resumes from (a checkpoint), and how far that state had come.

- `local` runs each job in a worker process that writes straight into the results folder.
- `ray` runs each job as one Ray task with one CPU, in a scratch folder on whichever node
  runs it: the task receives the folder's files, ships each new checkpoint back as it is
  written and returns every file at the end, which the driver writes into the results
  folder atomically: no node needs the driver's file system.

On either engine, a job whose worker dies (killed, out of memory, node lost) runs again
from the last checkpoint that reached the results folder, up to `RETRIES` times.  On
`local` one dead worker breaks the whole pool: the jobs queued or running beside it are
resubmitted too, without counting against them.
"""

import concurrent.futures
import multiprocessing
import os
import pathlib
import signal
import tempfile
import time

from keepaway_mj import atomic
from keepaway_mj.registry import Registry

ENGINES = Registry("engine")
RETRIES = 3                 # times a job may lose its worker before the sweep gives up
REPORT_EVERY_S = 0.5        # a worker's progress reports, at most this often


def cores() -> int:
  """The cores this process may use."""
  return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()


class Job:
  """What an engine asks of a job; a job subclasses it and sets what applies to it."""

  folder: str
  hours = 0.0               # the simulated hours it reports in all
  snapshot = None           # its file whose every new version is a state to resume from
  last_files = ()           # names of its files written after all others, in this order

  def resumes_from(self, folder) -> int:
    """How far a new attempt in `folder` starts (episodes, say), for the lost workers' report."""
    return 0


def read_files(folder) -> dict:
  """Every regular file under `folder` as {relative path: bytes}, leaving out temporary ones."""
  folder = pathlib.Path(folder)
  if not folder.is_dir():
    return {}
  return {p.relative_to(folder).as_posix(): p.read_bytes() for p in sorted(folder.rglob("*"))
          if p.is_file() and not p.name.startswith(".")}


def write_files(folder, files: dict, last=()) -> None:
  """Writes {relative path: bytes} into `folder`, each file atomically; the files named in
  `last` (a job's `last_files`, matched by file name) after the others, in that order."""
  folder = pathlib.Path(folder)
  def order(path):
    name = pathlib.PurePosixPath(path).name
    return (last.index(name) + 1 if name in last else 0, path)
  for name in sorted(files, key=order):
    with atomic.replacing(folder / name, "wb") as f:
      f.write(files[name])


class _Reporter:
  """A job's progress in the worker: cumulative hours, sent to the driver now and then."""

  def __init__(self, key, attempt, send):
    self.key, self.attempt, self.send = key, attempt, send
    self.hours, self.last = 0.0, 0.0

  def update(self, hours):
    self.hours += hours
    now = time.monotonic()
    if now - self.last >= REPORT_EVERY_S:
      self.flush()
      self.last = now

  def flush(self):
    self.send((self.key, self.attempt, self.hours, os.getpid()))


class _Driver:
  """What both engines share: submitted jobs by key, their attempts and workers' pids."""

  def __init__(self, root):
    self.root = pathlib.Path(root)
    self.jobs, self.attempts, self.pids = {}, {}, {}

  def submit(self, key, job):
    self.jobs[key] = job
    self.attempts[key] = self.attempts.get(key, -1) + 1
    self.pids.pop(key, None)      # known again once this attempt reports
    return self._submit(key, job, self.attempts[key])

  def _take(self, report):
    """A report (key, attempt, cumulative hours, pid) of the current attempt, or None."""
    key, attempt, hours, pid = report
    if attempt != self.attempts.get(key):
      return None
    self.pids[key] = pid
    return key, hours


@ENGINES.add("local", label="worker processes on this machine")
class LocalEngine(_Driver):
  """Jobs in a pool of forked worker processes that share the results folder."""

  def __init__(self, root, workers=None, address=None):
    if address is not None:
      raise ValueError("address is for the ray engine")
    super().__init__(root)
    self.workers = workers or cores()
    self.context = multiprocessing.get_context("fork")
    self.manager = self.context.Manager()     # a queue that survives a worker killed mid-put
    self.queue = self.manager.Queue()
    self.pool = None
    self.handles = {}         # each job's future: its key
    self.on_pool = set()      # the futures of the pool now running
    self.dead = set()         # the pids of the workers whose death broke the last pool
    self.reports_pending = []

  def _submit(self, key, job, attempt):
    if self.pool is None:
      self.pool = concurrent.futures.ProcessPoolExecutor(self.workers, mp_context=self.context)
    future = self.pool.submit(_run_local, key, attempt, job, str(self.root / job.folder),
                              self.queue)
    self.handles[future] = key
    self.on_pool.add(future)
    return future

  def wait(self, handles, timeout):
    """(finished, lost, requeued) among `handles` within `timeout` s; a job's own error is raised.

    A worker's death breaks the pool and fails every job on it: those that were running in
    the dead worker are lost; the others, queued or running in a worker the pool then
    stopped, are to be requeued.
    """
    concurrent.futures.wait(handles, timeout, concurrent.futures.FIRST_COMPLETED)
    if any(_broken(f) for f in handles if f in self.on_pool):
      self.dead = self._bury_pool()
    finished, lost, requeued = [], [], []
    for future in handles:
      if not future.done():
        continue
      key = self.handles.pop(future)
      self.on_pool.discard(future)
      if _broken(future):
        (lost if self.pids.get(key) in self.dead else requeued).append(future)
      else:
        future.result()
        finished.append(future)
    return finished, lost, requeued

  def _processes(self) -> list:
    return list(getattr(self.pool, "_processes", {}).values())     # no public way in 3.11

  def _bury_pool(self) -> set:
    """Shuts a broken pool down; returns the pids of the workers that died on their own.

    The pool stops its other workers with SIGTERM, so a worker that ended otherwise (a
    SIGKILL, the OOM killer, a crash) is one that broke it.  One ended by SIGTERM looks
    like the rest: then every worker counts as dead.
    """
    processes = self._processes()
    self.pool.shutdown(wait=False, cancel_futures=True)
    self.pool = None
    for process in processes:
      process.join(10)
      if process.exitcode is None:
        process.kill()
        process.join()
    # The pool failed its futures before stopping its workers: with them gone, all are done.
    concurrent.futures.wait(self.on_pool, 10)
    self.reports_pending += self._drain()      # every start report is in by now
    exits = {process.pid: process.exitcode for process in processes}
    return {pid for pid, code in exits.items() if code != -signal.SIGTERM} or set(exits)

  def _drain(self) -> list:
    """The reports of current attempts in the queue, taken."""
    out = []
    while True:
      try:
        report = self.queue.get_nowait()
      except Exception:    # queue.Empty, through the manager's proxy
        return out
      taken = self._take(report)
      if taken:
        out.append(taken)

  def reports(self) -> list:
    out, self.reports_pending = self.reports_pending + self._drain(), []
    return out

  def close(self, abort=False):
    """Shuts the pool down; `abort` (an error or an interrupt) stops the running jobs too."""
    if self.pool is not None:
      processes = self._processes()
      self.pool.shutdown(wait=not abort, cancel_futures=True)
      if abort:
        for process in processes:
          process.terminate()
    self.manager.shutdown()


def _broken(future) -> bool:
  """Whether `future` failed because its pool broke (a worker died)."""
  return (future.done() and not future.cancelled() and
          isinstance(future.exception(), concurrent.futures.process.BrokenProcessPool))


def _run_local(key, attempt, job, folder, queue):
  reporter = _Reporter(key, attempt, queue.put)
  reporter.flush()      # tells the driver which worker runs the job, before it starts
  job(pathlib.Path(folder), reporter)
  reporter.flush()


@ENGINES.add("ray", label="one Ray task per job, on a cluster or a local Ray")
class RayEngine(_Driver):
  """Jobs as Ray tasks (one CPU each) that ship their folders' files to and from the driver."""

  def __init__(self, root, workers=None, address=None):
    try:
      import ray
    except ImportError:
      raise ValueError('the ray engine needs Ray: pip install -e ".[ray]"') from None
    super().__init__(root)
    self.ray = ray
    if address is not None:
      ray.init(address=address, logging_level="warning")
    else:     # a local Ray; its workers import this very keepaway_mj, installed or not
      package_root = str(pathlib.Path(__file__).resolve().parents[2])
      ray.init(num_cpus=workers or cores(), include_dashboard=False, logging_level="warning",
               runtime_env={"env_vars": {"PYTHONPATH": package_root}})
    self.inbox = ray.remote(num_cpus=0)(_Inbox).remote()
    self.task = ray.remote(num_cpus=1, max_retries=0)(_run_ray)
    self.handles, self.reports_pending = {}, []
    self.lost_errors = tuple(getattr(ray.exceptions, name) for name in (
        "WorkerCrashedError", "NodeDiedError", "LocalRayletDiedError", "ObjectLostError",
        "OwnerDiedError", "ActorDiedError") if hasattr(ray.exceptions, name))

  def _submit(self, key, job, attempt):
    ref = self.task.remote(key, attempt, job, read_files(self.root / job.folder), self.inbox)
    self.handles[ref] = key
    return ref

  def wait(self, handles, timeout):
    """(finished, lost, requeued) among `handles` within `timeout` s (none requeued: each task
    is on its own); a job's own error is raised."""
    self.reports_pending += self._drain()     # snapshots first: a retry resumes from them
    ready, _ = self.ray.wait(list(handles), num_returns=len(handles), timeout=timeout)
    finished, lost = [], []
    for ref in ready:
      key = self.handles.pop(ref)
      try:
        files = self.ray.get(ref)
      except self.lost_errors:
        lost.append(ref)
        continue
      except self.ray.exceptions.RayTaskError as e:
        raise e.as_instanceof_cause() from None
      self.attempts[key] += 1        # later snapshots of this job are stale
      job = self.jobs[key]
      write_files(self.root / job.folder, files, job.last_files)
      finished.append(ref)
    if lost:
      self.reports_pending += self._drain()
    return finished, lost, []

  def _drain(self) -> list:
    hours, snapshots = self.ray.get(self.inbox.take.remote())
    for (key, attempt), files in snapshots.items():
      if attempt == self.attempts.get(key):
        job = self.jobs[key]
        write_files(self.root / job.folder, files, job.last_files)
    return [t for t in map(self._take, hours) if t]

  def reports(self) -> list:
    out, self.reports_pending = self.reports_pending, []
    return out

  def close(self, abort=False):
    self.ray.shutdown()     # a driver's exit also ends the tasks it still owns


class _Inbox:
  """A Ray actor holding the workers' latest progress and checkpoints until the driver takes them."""

  def __init__(self):
    self.hours, self.snapshots = [], {}

  def report(self, report):
    self.hours.append(report)

  def snapshot(self, key, attempt, files):
    self.snapshots[key, attempt] = files

  def take(self):
    taken = self.hours, self.snapshots
    self.hours, self.snapshots = [], {}
    return taken


class _Shipper(_Reporter):
  """A Ray task's progress: also ships its folder to the driver at each new version of the
  job's `snapshot`.

  `update` comes between episodes, never during a checkpoint's write, so the folder is
  consistent whenever it is read here.
  """

  def __init__(self, key, attempt, inbox, folder, snapshot):
    super().__init__(key, attempt, lambda report: inbox.report.remote(report))
    self.inbox, self.folder, self.snapshot = inbox, folder, snapshot
    self.stamp = self._stamp()

  def _stamp(self):
    if self.snapshot is None:
      return None
    try:
      s = os.stat(self.folder / self.snapshot)
    except FileNotFoundError:
      return None
    return s.st_ino, s.st_mtime_ns, s.st_size

  def update(self, hours):
    stamp = self._stamp()
    if stamp != self.stamp:
      import ray
      ray.get(self.inbox.snapshot.remote(self.key, self.attempt, read_files(self.folder)))
      self.stamp = stamp
    super().update(hours)


def _run_ray(key, attempt, job, files, inbox):
  with tempfile.TemporaryDirectory(prefix="keepaway-mj-") as scratch:
    folder = pathlib.Path(scratch) / "job"
    write_files(folder, files, job.last_files)
    shipper = _Shipper(key, attempt, inbox, folder, job.snapshot)
    job(folder, shipper)
    shipper.flush()
    return read_files(folder)


def execute(jobs: list, root, engine, progress=None, done_hours=None) -> list:
  """Runs `jobs` on `engine` until all have finished; returns the jobs that lost a worker.

  `progress.update(hours)` counts every job's simulated hours once, a retried job's
  included; `done_hours` {key: hours} are hours already counted (finished or resumed work).
  Each lost job is listed as {"folder", "attempt", "from_episode"}.
  """
  counted = dict(done_hours or {})
  order = {key: i for i, (key, _) in enumerate(jobs)}
  running = {engine.submit(key, job): key for key, job in jobs}
  lost_jobs, losses = [], {}
  try:
    while running:
      finished, lost, requeued = engine.wait(list(running), 0.5)
      for key, hours in engine.reports():
        hours = min(hours, engine.jobs[key].hours)     # the last episode ends past the total
        if progress is not None and hours > counted.get(key, 0.0):
          progress.update(hours - counted.get(key, 0.0))
        counted[key] = max(hours, counted.get(key, 0.0))
      for handle in finished:      # its last report may be stale by now: count it whole
        key = running.pop(handle)
        rest = engine.jobs[key].hours - counted.get(key, 0.0)
        if progress is not None and rest > 0:
          progress.update(rest)
        counted[key] = max(engine.jobs[key].hours, counted.get(key, 0.0))
      resubmit = [running.pop(handle) for handle in requeued]     # not their fault
      for handle in lost:
        key = running.pop(handle)
        job = engine.jobs[key]
        losses[key] = losses.get(key, 0) + 1
        if losses[key] > RETRIES:
          raise RuntimeError(f"{job.folder}: its worker was lost {RETRIES + 1} times")
        lost_jobs.append({"folder": job.folder, "attempt": losses[key],
                          "from_episode": job.resumes_from(engine.root / job.folder)})
        resubmit.append(key)
      for key in sorted(resubmit, key=order.get):      # in the jobs' own order
        running[engine.submit(key, engine.jobs[key])] = key
  except BaseException:
    engine.close(abort=True)
    raise
  engine.close()
  return lost_jobs

