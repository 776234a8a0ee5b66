"""The `@kernel` decorator: numba's `njit`, with an on-disk cache that cannot go stale or crash.

numba keys its own cache on each kernel's file alone, so a kernel that calls one in another
file keeps the old callee after an edit.  And it names a kernel's machine code by a count
that starts at 1 in every process: two processes that compile one kernel for different
record types (a 3v2 and a 5v4 team) give both the same symbol, and a later process that
loads both runs one's code for the other's call and crashes (signal 11).

Here every kernel of the package is cached in one folder keyed on a hash of every source a
kernel can depend on (`sources`), of numba's, llvmlite's, numpy's and Python's versions and
of the CPU: any edit gives a new, empty folder.  The count starts at random in each process
(`_new_names`).  Each load and compile of the folder happens under one inter-process lock, so
no two processes write its index at once, and numba writes each file whole (a temporary file,
then a rename), so no process reads a file another is still writing.

The folder is `<root>/<key>`, where root is `$NUMBA_CACHE_DIR/keepaway-mj` if that is set,
else `$KEEPAWAY_MJ_CACHE_DIR/kernels`, else `~/.cache/keepaway-mj/kernels` (`$XDG_CACHE_HOME`).  A key's
folder unused for `PRUNE_DAYS` is removed when a new one is made.  On a cold cache the
first compile says so on stderr, with its progress (`KEEPAWAY_MJ_QUIET=1` silences it).
"""

import contextlib
import functools
import hashlib
import itertools
import os
import pathlib
import re
import shutil
import sys
import tempfile
import threading
import time

import llvmlite
import llvmlite.binding
import numba
import numpy as np
from numba.core import bytecode, caching
from numba.core.registry import CPUDispatcher

try:
  import fcntl
except ImportError:         # Windows: no inter-process lock; numba's file writes stay atomic
  fcntl = None

PACKAGE = pathlib.Path(__file__).resolve().parent
DECORATED = re.compile(r"^@(?:kernels\.)?kernel\s*$", re.M)     # a kernel's decorator line
PRUNE_DAYS = 14
KEY_PATTERN = re.compile("[0-9a-f]{16}")     # what `key` returns: only such folders are pruned
REPORT_EVERY_S = 5.0        # progress lines this often when stderr is not a terminal


def _module_files(module: str) -> list[pathlib.Path]:
  """The package's file(s) for dotted `module`: a module file or a package's __init__.py."""
  parts = module.split(".")
  if parts[0] != PACKAGE.name:
    return []
  base = PACKAGE.joinpath(*parts[1:])
  return [p for p in (base.with_suffix(".py"), base / "__init__.py") if p.is_file()]


IMPORT = re.compile(r"^(?:from\s+(\.*)([\w.]*)\s+import\s+(\([^)]*\)|[^\n]*)|import\s+([^\n]+))", re.M)


def _imports(path: pathlib.Path) -> set[pathlib.Path]:
  """The package's files that `path` imports at its top level (a kernel may read their globals
  when it compiles)."""
  package = list(path.relative_to(PACKAGE.parent).parts[:-1])
  found = set()
  for dots, module, names, plain in IMPORT.findall(path.read_text(encoding="utf-8")):
    if plain:
      for name in plain.split(","):
        found.update(_module_files(name.split()[0]))
      continue
    if dots:        # relative: up from this file's package
      module = ".".join(package[:len(package) - len(dots) + 1] + ([module] if module else []))
    names = [n.split()[0] for n in names.strip("()").replace("\n", " ").split(",") if n.split()]
    submodules = [f for n in names for f in _module_files(f"{module}.{n}")]
    found.update(submodules)
    if len(submodules) < len(names):      # some names are the module's own globals
      found.update(_module_files(module))
  return found


@functools.cache
def sources() -> tuple[pathlib.Path, ...]:
  """Every file that holds a kernel, and every package file those import, transitively."""
  todo = [p for p in PACKAGE.rglob("*.py") if DECORATED.search(p.read_text(encoding="utf-8"))]
  seen = set()
  while todo:
    path = todo.pop()
    if path not in seen:
      seen.add(path)
      todo.extend(_imports(path) - seen)
  return tuple(sorted(seen))


@functools.cache
def key() -> str:
  """The cache's key: the sources' contents, the compilers' versions and the CPU."""
  h = hashlib.sha256()
  for path in sources():
    h.update(path.relative_to(PACKAGE).as_posix().encode() + b"\0" + path.read_bytes() + b"\0")
  cpu = numba.config.CPU_NAME or llvmlite.binding.get_host_cpu_name()
  features = numba.config.CPU_FEATURES or llvmlite.binding.get_host_cpu_features().flatten()
  for part in (numba.__version__, llvmlite.__version__, np.__version__, sys.version, cpu,
               features):
    h.update(str(part).encode() + b"\0")
  return h.hexdigest()[:16]


def root() -> pathlib.Path:
  """The folder that holds one cache folder per key."""
  if os.environ.get("NUMBA_CACHE_DIR"):
    return pathlib.Path(os.environ["NUMBA_CACHE_DIR"]) / "keepaway-mj"
  if os.environ.get("KEEPAWAY_MJ_CACHE_DIR"):
    return pathlib.Path(os.environ["KEEPAWAY_MJ_CACHE_DIR"]) / "kernels"
  base = os.environ.get("XDG_CACHE_HOME") or pathlib.Path.home() / ".cache"
  return pathlib.Path(base) / "keepaway-mj" / "kernels"


@functools.cache
def folder() -> pathlib.Path:
  """This code's cache folder, made if need be (in the temporary folder if root is not
  writable); pruning old keys' folders when it is new."""
  for base in (root(), pathlib.Path(tempfile.gettempdir()) / f"keepaway-mj-{os.getuid()}"):
    path = base / key()
    try:
      new = not path.is_dir()
      path.mkdir(parents=True, exist_ok=True)
      tempfile.TemporaryFile(dir=path).close()
    except OSError:
      continue
    if new:
      prune(base, keep=path)
    return path
  raise RuntimeError(f"keepaway-mj cannot write its kernel cache in {root()} nor in "
                     f"{tempfile.gettempdir()}; set KEEPAWAY_MJ_CACHE_DIR to a writable folder")


def prune(base: pathlib.Path, keep: pathlib.Path, days: float = PRUNE_DAYS) -> list:
  """Removes the key folders in `base` but `keep` that no process has used for `days`; returns
  them.  A folder whose lock another process holds is left alone."""
  removed, cutoff = [], time.time() - days * 86400
  for path in base.iterdir():
    if (path == keep or not path.is_dir() or not KEY_PATTERN.fullmatch(path.name)
        or _last_used(path) > cutoff):
      continue
    with _try_lock(path) as locked:
      if locked:
        shutil.rmtree(path, ignore_errors=True)
        removed.append(path)
    path.with_name(path.name + ".lock").unlink(missing_ok=True)
  return removed


def _last_used(path: pathlib.Path) -> float:
  stamp = path / ".last-used"
  return (stamp if stamp.exists() else path).stat().st_mtime


@contextlib.contextmanager
def _try_lock(path: pathlib.Path):
  """Yields whether the lock of cache folder `path` was free (and holds it if so)."""
  if fcntl is None:
    yield True
    return
  with open(path.with_name(path.name + ".lock"), "a") as f:
    try:
      fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
      yield False
      return
    try:
      yield True
    finally:
      fcntl.flock(f, fcntl.LOCK_UN)


class _Lock:
  """The cache folder's inter-process lock, reentrant within a process (a kernel's compile
  compiles its callees), and the time spent holding it."""

  def __init__(self):
    self._reset()
    os.register_at_fork(after_in_child=self._reset)

  def _reset(self):
    self._thread, self._depth, self._file = threading.RLock(), 0, None
    self.seconds, self.used = 0.0, False

  @contextlib.contextmanager
  def held(self):
    with self._thread:
      if self._depth == 0:
        start = time.perf_counter()
        path = folder()
        self._file = open(path.with_name(path.name + ".lock"), "a")
        if fcntl is not None:
          try:
            fcntl.flock(self._file, fcntl.LOCK_EX | fcntl.LOCK_NB)
          except BlockingIOError:
            _progress.say(f"waiting for another process compiling the kernels ({path})")
            fcntl.flock(self._file, fcntl.LOCK_EX)
        if not self.used:
          (path / ".last-used").touch()
          self.used = True
      self._depth += 1
      try:
        yield
      finally:
        self._depth -= 1
        if self._depth == 0:
          if fcntl is not None:
            fcntl.flock(self._file, fcntl.LOCK_UN)
          self._file.close()
          self.seconds += time.perf_counter() - start
          _progress.finished()


class _Progress:
  """Tells stderr, on a cold cache, that the kernels compile once, and how far they are."""

  def __init__(self):
    self.compiled, self.started, self.shown = 0, None, 0.0
    self.write = None       # a function of one line (tqdm.write, say) instead of stderr

  def _quiet(self) -> bool:
    return bool(os.environ.get("KEEPAWAY_MJ_QUIET"))

  def say(self, text: str) -> None:
    if self._quiet():
      return
    if self.write is not None:
      self.write(f"keepaway-mj: {text}")
    else:
      print(f"keepaway-mj: {text}", file=sys.stderr, flush=True)

  def compiling(self, py_func) -> None:
    """A kernel is not in the cache: numba compiles it now."""
    now = time.perf_counter()
    if self.started is None:
      self.started = now
      self.say("compiling the numba kernels, once for this version of the code (about a minute "
               f"of CPU); later runs load them from {folder()}")
    self.compiled += 1
    if self._quiet():
      return
    line = f"  compiling kernel {self.compiled} ({py_func.__name__}), {now - self.started:.0f} s"
    if self.write is None and sys.stderr.isatty():      # one line, rewritten
      print("\r" + line.ljust(72), end="", file=sys.stderr, flush=True)
      self.shown = now
    elif now - self.shown >= REPORT_EVERY_S:
      self.say(line.strip())
      self.shown = now

  def finished(self) -> None:
    """The outermost compile is over: ends a progress line left open on a terminal."""
    if self.shown and self.write is None and sys.stderr.isatty() and not self._quiet():
      print(file=sys.stderr, flush=True)
      self.shown = 0.0


_lock = _Lock()
_progress = _Progress()


def _new_names() -> None:
  """Starts numba's count of compiled functions, which names their machine code, at random.

  From 1 in every process, two processes' first compiles of one kernel for different record
  types (a 3v2 and a 5v4 team's) get the same symbol; loaded from the cache into one process,
  the second resolves to the first's code, and the process crashes in it.
  """
  bytecode.FunctionIdentity._unique_ids = itertools.count(int.from_bytes(os.urandom(6), "big"))


_new_names()
os.register_at_fork(after_in_child=_new_names)


def compile_seconds() -> float:
  """Seconds this process has spent compiling or loading kernels (waiting for the lock too)."""
  return _lock.seconds


def report_to(write) -> None:
  """Sends the compile messages to `write` (a function of one line; None: stderr), so they
  do not break a progress bar."""
  _progress.write = write


def compiled() -> int:
  """How many kernel specialisations this process compiled (not found in the cache)."""
  return _progress.compiled


class _Locator(caching._CacheLocator):
  """Puts a kernel's files in the key's folder, under its module's package path."""

  def __init__(self, py_func, py_file):
    self._lineno = py_func.__code__.co_firstlineno
    relative = pathlib.Path(py_file).resolve().relative_to(PACKAGE).parent
    self._path = folder() / relative

  def ensure_cache_path(self):
    self._path.mkdir(parents=True, exist_ok=True)

  def get_cache_path(self):
    return str(self._path)

  def get_source_stamp(self):
    return key()

  def get_disambiguator(self):
    return str(self._lineno)

  @classmethod
  def from_function(cls, py_func, py_file):
    return cls(py_func, py_file)


class _CacheImpl(caching.CompileResultCacheImpl):
  _locator_classes = [_Locator]


class _Cache(caching.FunctionCache):
  """numba's function cache in the key's folder; an entry that does not load (a file cut short
  by a full disk, say) is compiled again."""

  _impl_class = _CacheImpl

  def load_overload(self, sig, target_context):
    try:
      result = super().load_overload(sig, target_context)
    except Exception:       # a damaged entry fails in pickle or in numba's rebuild, any way
      result = None
    if result is None:
      _progress.compiling(self._py_func)
    return result


class _Kernel(CPUDispatcher):
  """numba's CPU dispatcher whose compiles (and cache loads) hold the cache's lock."""

  def enable_caching(self):
    self._cache = _Cache(self.py_func)

  def compile(self, sig):
    with _lock.held():
      return super().compile(sig)


def kernel(func):
  """`numba.njit(cache=True)`, cached as this module says."""
  disp = _Kernel(py_func=func, locals={}, targetoptions={"nopython": True, "boundscheck": None})
  disp.enable_caching()
  return disp
