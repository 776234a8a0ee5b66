"""The kernels' cache (`keepaway_mj.kernels`): edits are seen, concurrent first runs are safe.

Each test runs fresh interpreters on a copy of the package with a cache folder of its own, as
a user would after editing a kernel; none wipes a cache by hand.
"""

import os
import pathlib
import shutil
import subprocess
import sys
import time

import pytest

from keepaway_mj import constants, kernels
from keepaway_mj.skills import taker

PACKAGE = kernels.PACKAGE


def copy_package(tmp_path) -> pathlib.Path:
  """The package copied under tmp_path/src, without compiled files."""
  src = tmp_path / "src"
  shutil.copytree(PACKAGE, src / PACKAGE.name, ignore=shutil.ignore_patterns("__pycache__"))
  return src


def child_env(src, cache) -> dict:
  env = {k: v for k, v in os.environ.items() if k not in ("NUMBA_CACHE_DIR", "PYTHONPATH")}
  return {**env, "PYTHONPATH": str(src), "KEEPAWAY_MJ_CACHE_DIR": str(cache),
          "KEEPAWAY_MJ_QUIET": "1", "MUJOCO_GL": "disable"}


def run_child(src, cache, code: str, timeout=900) -> str:
  """Runs `code` in a fresh interpreter that imports the copy in `src`; returns its stdout."""
  prologue = ("import keepaway_mj, pathlib; "
              f"assert pathlib.Path(keepaway_mj.__file__).is_relative_to({str(src)!r})\n")
  run = subprocess.run([sys.executable, "-c", prologue + code], env=child_env(src, cache), cwd=src,
                       capture_output=True, text=True, timeout=timeout)
  assert run.returncode == 0, run.stderr[-3000:]
  return run.stdout


def edit(path: pathlib.Path, old: str, new: str) -> None:
  text = path.read_text()
  assert text.count(old) == 1, f"{old!r} not once in {path}"
  path.write_text(text.replace(old, new))


KICK_GAIN = """
import numpy as np
from keepaway_mj import constants, kernels
from keepaway_mj.skills import kicking
c = constants.make(20.0)[0]
# the ball 0.5 m straight ahead of object 1: f = 1 - 0.25 * (0.5 - touch) / margin
print(kicking.kick_gain(1, np.array([[0.5, 0.0], [0.0, 0.0]]), 0.0, c), kernels.compiled())
"""


def test_an_edit_of_a_callee_in_another_file_is_seen(tmp_path):
  src, cache = copy_package(tmp_path), tmp_path / "cache"
  gain, compiled = map(float, run_child(src, cache, KICK_GAIN).split())
  c = constants.make(20.0)[0]
  c = {name: c[name] for name in c.dtype.names}
  f = 1 - c["kick_dist_weight"] * (0.5 - c["touch"]) / c["kickable_margin"]     # the server's kick rule
  assert gain == pytest.approx(c["kick_accel_full"] * f, rel=1e-12)
  assert compiled > 0
  again, compiled = map(float, run_child(src, cache, KICK_GAIN).split())
  assert (again, compiled) == (gain, 0)         # a fresh process loads it all
  # kick_gain (skills/kicking.py) calls server.kick_effectiveness: make every kick half power.
  edit(src / "keepaway_mj" / "server.py", "  gap = max(distance - touch, 0.0)\n",
       "  return 0.5\n")
  edited, compiled = map(float, run_child(src, cache, KICK_GAIN).split())
  assert compiled > 0
  assert edited == pytest.approx(c["kick_accel_full"] * 0.5, rel=1e-12)


CHASE = '''

@TAKERS.add("chase", label="every taker only chases the ball (a test's)")
@kernel
def chase_only(me, pos, vel, facing, conf, heading, neck, keepers, speed, chase, c, out):
  """Fills `out` with taker object `me`'s GoToBall; never holds the ball."""
  _go(me, pos, vel, conf, heading, keepers, chase, c, out)
  neck_toward(heading, neck, speed, math.atan2(pos[0, 1] - pos[me, 1], pos[0, 0] - pos[me, 0]),
              c, out)
  return GOTOBALL

'''

PLAY = """
import sys
from keepaway_mj.experiments import benchmarks
from keepaway_mj.play.game import Game
for strategy in sys.argv[1:]:
  print(strategy, sum(e.cycles for e in benchmarks.evaluate("hand", 3, 5, Game(takers_strategy=strategy))))
"""


def strategies_cycles(src, cache, *strategies) -> dict:
  out = run_child(src, cache, f"import sys; sys.argv[1:] = {list(strategies)!r}\n" + PLAY)
  return {name: int(cycles) for name, cycles in (line.split() for line in out.splitlines())}


def test_a_taker_strategy_registered_as_documented_plays_its_own_game(tmp_path):
  src, cache = copy_package(tmp_path), tmp_path / "cache"
  if kernels.folder().is_dir():       # start from this code's warm cache, as a user would
    shutil.copytree(kernels.folder(), cache / "kernels" / kernels.key())
  before = strategies_cycles(src, cache, *taker.TAKERS)
  # docs/ARCHITECTURE.md: register it in TAKERS and give it its branch in `play`.
  path = src / "keepaway_mj" / "skills" / "taker.py"
  edit(path, "\n\ndef number(name: str) -> int:", CHASE.rstrip("\n") + "\n\n\ndef number(name: str) -> int:")
  # Its number is its place in TAKERS: after every strategy already there.
  branch = (f"  if strategy == {len(taker.TAKERS)}:\n    return chase_only(me, pos, vel, facing, "
            "conf, heading, neck, keepers, speed, chase, c, out)\n")
  edit(path, "  if strategy == 0:\n", branch + "  if strategy == 0:\n")
  after = strategies_cycles(src, cache, *taker.TAKERS, "chase")
  assert {name: after[name] for name in before} == before
  assert after["chase"] not in before.values()


GAME = """
import sys
from keepaway_mj.experiments import benchmarks
from keepaway_mj.play.game import Game
for game in sys.argv[1:]:
  keepers, takers = map(int, game.split("v"))
  benchmarks.evaluate("hand", 2, 0, Game(keepers=keepers, takers=takers))
"""


def test_first_runs_at_once_then_two_games_in_one_process(tmp_path):
  """Four cold processes of different K v T at once, one of them the command line's benchmarks
  (numba's own cache could leave two kernels under one name, and a later 3v2-then-5v4 process
  died in physics); each says what it is doing, and none compiles later."""
  src, cache = copy_package(tmp_path), tmp_path / "cache"
  env = {k: v for k, v in child_env(src, cache).items() if k != "KEEPAWAY_MJ_QUIET"}
  cli = ("from keepaway_mj import cli; raise SystemExit(cli.main(['benchmarks', '--episodes', "
         f"'1', '--out', {str(tmp_path / 'bench')!r}]))")
  commands = {"3v2 benchmarks": ["-c", cli], **{game: ["-c", GAME, game] for game in
                                                 ("4v3", "5v4", "4v2")}}
  procs = {name: subprocess.Popen([sys.executable, *args], env=env, cwd=src,
                                  stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
           for name, args in commands.items()}
  said = {}
  for name, proc in procs.items():
    _, said[name] = proc.communicate(timeout=1800)
    assert proc.returncode == 0, f"{name}: exit {proc.returncode}\n{said[name][-3000:]}"
  assert (tmp_path / "bench" / "benchmarks.json").is_file()
  assert any("compiling the numba kernels, once for this version" in s for s in said.values())
  assert any("compiling kernel" in s for s in said.values())
  run = subprocess.run([sys.executable, "-c", GAME, "3v2", "5v4"], env=env, cwd=src,
                       capture_output=True, text=True, timeout=900)
  assert run.returncode == 0, f"exit {run.returncode}\n{run.stderr[-3000:]}"
  assert "compiling" not in run.stderr


def test_a_damaged_cache_entry_is_compiled_again(tmp_path):
  src, cache = copy_package(tmp_path), tmp_path / "cache"
  gain, _ = run_child(src, cache, KICK_GAIN).split()
  entries = list(cache.rglob("*.nbc"))
  assert entries
  for path in entries:          # as a full disk or a kill might leave them
    path.write_bytes(path.read_bytes()[:40])
  again, compiled = run_child(src, cache, KICK_GAIN).split()
  assert again == gain and int(compiled) > 0


def test_prune_removes_only_old_keys_folders(tmp_path):
  old, recent, other = "0123456789abcdef", "fedcba9876543210", "rcss"
  for name in (old, recent, other, kernels.key()):
    (tmp_path / name).mkdir()
  month_ago = time.time() - 30 * 86400
  for name in (old, other):
    os.utime(tmp_path / name, (month_ago, month_ago))
  removed = kernels.prune(tmp_path, keep=tmp_path / kernels.key())
  assert removed == [tmp_path / old]
  assert sorted(p.name for p in tmp_path.iterdir() if p.is_dir()) == sorted(
      [recent, other, kernels.key()])


def test_the_cache_root_follows_the_environment(monkeypatch, tmp_path):
  monkeypatch.delenv("NUMBA_CACHE_DIR", raising=False)
  monkeypatch.setenv("KEEPAWAY_MJ_CACHE_DIR", str(tmp_path))
  assert kernels.root() == tmp_path / "kernels"
  monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "numba"))       # numba's own wins
  assert kernels.root() == tmp_path / "numba" / "keepaway-mj"
  monkeypatch.delenv("NUMBA_CACHE_DIR")
  monkeypatch.delenv("KEEPAWAY_MJ_CACHE_DIR")
  monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
  assert kernels.root() == tmp_path / "xdg" / "keepaway-mj" / "kernels"


def test_every_kernel_file_and_what_it_imports_is_in_the_key():
  import importlib
  import inspect
  import pkgutil
  found = set()
  for module in pkgutil.walk_packages([str(PACKAGE)], "keepaway_mj."):
    try:
      loaded = importlib.import_module(module.name)
    except ImportError:        # an optional extra's adapter
      continue
    found |= {pathlib.Path(inspect.getfile(v.py_func)) for v in vars(loaded).values()
              if isinstance(v, kernels._Kernel)}
  names = {p.relative_to(PACKAGE).as_posix() for p in kernels.sources()}
  assert len(found) > 15 and {p.relative_to(PACKAGE).as_posix() for p in found} <= names
  # params' numbers and the skills' command codes reach the kernels through imports
  assert {"params.py", "constants.py", "skills/__init__.py", "tilecoding/tiles.py"} <= names
  assert not any(n.startswith(("experiments/", "adapters/", "views/")) for n in names)
