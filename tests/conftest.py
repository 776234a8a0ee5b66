"""Shared test helpers.  Tests run headless."""

import os

os.environ["MUJOCO_GL"] = "disable"

import numpy as np  # noqa: E402
import pytest  # noqa: E402

from keepaway_mj import tasks  # noqa: E402


def place(env, positions=None, velocities=None, headings=None):
  """Overwrites the true state of a reset environment (positions m, velocities m/cycle)."""
  physics = env.physics
  if positions is not None:
    physics.set_positions(np.asarray(positions, float))
  if velocities is not None:
    physics.set_velocities(np.asarray(velocities, float))
  if headings is not None:
    physics.set_headings(np.asarray(headings, float))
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
  place(env, positions, np.zeros_like(positions), np.zeros(env.task.players))
  return env


def idle(env):
  """An all-zero action."""
  return np.zeros((env.task.players, 5))
