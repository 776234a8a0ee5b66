"""Shared test helpers.  Tests run headless."""

import os

os.environ["MUJOCO_GL"] = "disable"

import pathlib  # noqa: E402
import subprocess  # noqa: E402

import numpy as np  # noqa: E402
import pytest  # noqa: E402

from keepaway_mj import tasks  # noqa: E402
from keepaway_mj.server import DASH, KICK, NONE, TURN  # noqa: E402, F401  (the tests' command codes)


def place(env, positions=None, velocities=None, headings=None, necks=None):
  """Overwrites the true state of a reset environment (positions m, stored velocities m/cycle,
  headings and necks radians)."""
  physics = env.physics
  if positions is not None:
    physics.set_positions(np.asarray(positions, float))
  if velocities is not None:
    physics.set_velocities(np.asarray(velocities, float))
  if headings is not None:
    physics.set_headings(np.asarray(headings, float))
  if necks is not None:
    physics.set_necks(np.asarray(necks, float))
  physics.forward()


def spread_out(players, region=20.0):
  """Player positions far from the origin and from each other, for isolated tests."""
  half = region / 2 - 1.0
  xs = np.linspace(-half, half, players)
  return np.stack([xs, np.full(players, half)], axis=1)


@pytest.fixture
def quiet_env():
  """The default task without noise, reset, with the ball at the origin and players away."""
  env = tasks.load(noise=False, seed=0)
  env.reset()
  positions = np.vstack([[0.0, 0.0], spread_out(env.task.players)])
  place(env, positions, np.zeros_like(positions), np.zeros(env.task.players),
        np.zeros(env.task.players))
  return env


def idle(env):
  """An action in which nobody does anything."""
  return tasks.no_op(env.task.players)


def command(env, player, kind, power=0.0, direction=0.0, neck=0.0, action=None):
  """`action` (default idle) with one player's command set; returns the action."""
  action = idle(env) if action is None else action
  action["command"][player] = kind
  action["power"][player] = power
  action["direction"][player] = direction
  action["neck"][player] = neck
  return action


SERVER_BUILD = pathlib.Path(__file__).resolve().parents[1] / "server" / "build.sh"


@pytest.fixture(scope="session")
def server_bin():
  """The folder with the real server's binaries: `KEEPAWAY_MJ_RCSS_BIN`, an existing build of
  server/build.sh, or one it makes now (a few minutes, once per source and patch set) where
  the tarballs are; else the test is skipped with the reason."""
  if os.environ.get("KEEPAWAY_MJ_RCSS_BIN"):
    return os.environ["KEEPAWAY_MJ_RCSS_BIN"]
  where = subprocess.run(["bash", str(SERVER_BUILD), "--where"], capture_output=True, text=True)
  if where.returncode == 0:
    return where.stdout.strip().splitlines()[-1]
  build = subprocess.run(["bash", str(SERVER_BUILD)], capture_output=True, text=True)
  if build.returncode == 0:
    return build.stdout.strip().splitlines()[-1]
  pytest.skip("the real soccer server cannot be built here: "
              f"{(build.stderr or build.stdout).strip()[-500:]}")
