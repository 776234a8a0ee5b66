"""The skills' predictive model (`skills/motion.py`) equals the task's physics with noise off,
cycle for cycle: what the players foresee is what the server then does."""

import math

import numpy as np
import pytest

from conftest import DASH, KICK, NONE, TURN, command, idle, place, spread_out
from keepaway_mj import constants, tasks
from keepaway_mj.skills import motion

C = constants.make(20.0)[0]
TOL = 1e-9
# Keeper 0's commands, one a cycle: dashes (full, partial, backward, from top speed), turns
# moving and at rest, nothing.
COMMANDS = [(DASH, 1.0, 0.0), (DASH, 1.0, 0.0), (TURN, 0.0, 0.3), (DASH, 0.5, 0.0),
            (NONE, 0.0, 0.0), (TURN, 0.0, -1.0), (DASH, -0.8, 0.0), (DASH, 1.0, 0.0),
            (DASH, 1.0, 0.0), (DASH, 1.0, 0.0), (NONE, 0.0, 0.0), (NONE, 0.0, 0.0),
            (TURN, 0.0, 0.05), (DASH, 0.2, 0.0)]


def quiet(ball=(0.0, 0.0), ball_v=(0.0, 0.0), me=(-3.0, -2.0), me_v=(0.0, 0.0), heading=0.7):
  """The task without noise, keeper 0 and the ball placed, everyone else far away."""
  env = tasks.load(noise=False, seed=0)
  env.reset()
  players = env.task.players
  positions = np.vstack([ball, spread_out(players)])
  positions[1] = me
  velocities = np.zeros_like(positions)
  velocities[0], velocities[1] = ball_v, me_v
  headings = np.zeros(players)
  headings[0] = heading
  place(env, positions, velocities, headings, np.zeros(players))
  return env


def step(env, action):
  assert not env.step(action).last(), "the constructed situation ended the episode"


def state(env, j):
  p = env.physics
  return (*p.positions()[j], *p.velocities()[j])


def test_advance_is_the_players_cycle():
  env = quiet(me_v=(0.2, -0.1))
  x, y, vx, vy = state(env, 1)
  heading = env.physics.headings()[0]
  for kind, power, direction in COMMANDS:
    row = np.array([kind, power, direction, 0.0])
    x, y, vx, vy, heading = motion.advance(x, y, vx, vy, heading, row, C)
    step(env, command(env, 0, kind, power, direction))
    np.testing.assert_allclose((x, y, vx, vy), state(env, 1), atol=TOL)
    assert math.remainder(heading - env.physics.headings()[0], 2 * math.pi) == pytest.approx(
        0.0, abs=TOL)


def test_advance_along_a_unit_vector_is_advance():
  x, y, vx, vy, heading = -3.0, -2.0, 0.3, 0.2, 0.7
  ux, uy = math.cos(heading), math.sin(heading)
  for kind, power, direction in COMMANDS:
    row = np.array([kind, power, direction, 0.0])
    value = direction if kind == TURN else power
    along = motion.advance_along(x, y, vx, vy, ux, uy, kind, value, C)
    x, y, vx, vy, heading = motion.advance(x, y, vx, vy, heading, row, C)
    ux, uy = along[4], along[5]
    np.testing.assert_allclose(along[:4], (x, y, vx, vy), atol=1e-12)
    np.testing.assert_allclose((ux, uy), (math.cos(heading), math.sin(heading)), atol=1e-12)


def test_a_coasting_player_and_a_free_ball_go_where_predicted():
  env = quiet(ball=(-4.0, 3.0), ball_v=(0.6, -0.3), me_v=(0.8, 0.5))
  me, ball = state(env, 1), state(env, 0)
  for n in range(1, 12):
    step(env, idle(env))
    np.testing.assert_allclose(motion.coast(*me, n, C), state(env, 1)[:2], atol=TOL)
    np.testing.assert_allclose(motion.coast(*me, n, C),
                               np.add(me[:2], np.multiply(me[2:], motion.travelled_by_terms(
                                   n, C["player_decay"]))), atol=1e-12)
    np.testing.assert_allclose(motion.ball_after(*ball, n, C), state(env, 0)[:2], atol=TOL)


def test_a_kicked_ball_goes_where_predicted_and_slows_as_start_speed_says():
  env = quiet(ball=(-7.0, -7.0), me=(-7.5, -7.0), heading=0.0)
  step(env, command(env, 0, KICK, 0.3, 0.25))
  ball = state(env, 0)
  v0 = math.hypot(*ball[2:]) / C["ball_decay"]      # the kick's speed, before its first decay
  covered = v0
  for n in range(1, 10):
    step(env, idle(env))
    x, y, vx, vy = state(env, 0)
    np.testing.assert_allclose(motion.ball_after(*ball, n, C), (x, y), atol=TOL)
    covered += math.hypot(*ball[2:]) * C["ball_decay"] ** (n - 1)
    # From the kick on it has covered `covered` and now moves at its stored speed.
    assert motion.start_speed(covered, math.hypot(vx, vy), C["ball_decay"]) == pytest.approx(
        v0, abs=TOL)


def test_the_decay_series_forms_agree():
  for decay in (C["ball_decay"], C["player_decay"]):
    for n in range(8):
      assert motion.travelled(decay ** n, decay) == pytest.approx(
          motion.travelled_by_terms(n, decay), abs=1e-12)
      v = motion.first_speed(3.0, max(n, 1), decay)
      assert v * motion.travelled(decay ** max(n, 1), decay) == pytest.approx(3.0, abs=1e-12)
    assert motion.settled(1.0, decay) == pytest.approx(motion.travelled_by_terms(1000, decay))


def test_a_dash_from_top_speed_is_capped_as_the_task_caps_it():
  env = quiet(me_v=(C["player_speed_max"], 0.0), heading=0.0)
  x, y, vx, vy = state(env, 1)
  nvx, nvy = motion.dash_step(vx, vy, 1.0, 0.0, 1.0, C)
  assert math.hypot(nvx, nvy) == pytest.approx(C["player_speed_max"], abs=1e-12)
  assert motion.dash_speed(C["player_speed_max"], C) == C["player_speed_max"]
  step(env, command(env, 0, DASH, 1.0))
  np.testing.assert_allclose(state(env, 1)[:2], (x + nvx, y + nvy), atol=TOL)
