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
from keepaway_mj import constants, kernels
from keepaway_mj.skills import kicking
c = constants.make(20.0)[0]
# the ball 0.5 m straight ahead: f = 1 - 0.25 * (0.5 - touch) / margin
print(kicking.kick_gain(0.0, 0.0, 0.0, 0.5, 0.0, c), kernels.compiled())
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
for strategy in sys.argv[1:]:
  print(strategy, sum(e.cycles for e in benchmarks.evaluate("hand", 3, 5, takers_strategy=strategy)))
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
  edit(path, "  if strategy == 0:\n", "  if strategy == 2:\n    return chase_only(me, pos, vel, facing, "
       "conf, heading, neck, keepers, speed, chase, c, out)\n  if strategy == 0:\n")
  after = strategies_cycles(src, cache, *taker.TAKERS, "chase")
  assert {name: after[name] for name in before} == before
  assert after["chase"] not in before.values()


GAME = """
import sys
from keepaway_mj.experiments import benchmarks
for game in sys.argv[1:]:
  keepers, takers = map(int, game.split("v"))
  benchmarks.evaluate("hand", 2, 0, keepers=keepers, takers=takers)
"""


def test_first_runs_at_once_then_two_games_in_one_process(tmp_path):
  """Four cold processes of different K v T compile at once (numba's own cache could leave an
  index naming another process's code, and a later 3v2-then-5v4 process died in physics)."""
  src, cache = copy_package(tmp_path), tmp_path / "cache"
  env = child_env(src, cache)
  games = ["3v2", "4v3", "5v4", "4v2"]
  procs = [subprocess.Popen([sys.executable, "-c", GAME, game], env=env, cwd=src,
                            stderr=subprocess.PIPE, text=True) for game in games]
  for game, proc in zip(games, procs):
    _, err = proc.communicate(timeout=1800)
    assert proc.returncode == 0, f"{game}: exit {proc.returncode}\n{err[-3000:]}"
  run = subprocess.run([sys.executable, "-c", GAME, "3v2", "5v4"], env=env, cwd=src,
                       capture_output=True, text=True, timeout=900)
  assert run.returncode == 0, f"exit {run.returncode}\n{run.stderr[-3000:]}"
