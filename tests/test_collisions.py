"""The server's collision rule (reference, "Collisions"), case by case, noise off."""

import math

import numpy as np
import pytest

from conftest import DASH
from keepaway_mj import tasks
from test_motion import (BALL_DECAY, BOUNCE, PLAYER_DECAY, TOL, Server, act, field, idle_for,
                         outcomes, run, same, setup)


def test_a_ball_inside_a_player_is_split_evenly_whatever_the_masses():
  env = field()
  # Ball 0.2 m from keeper 0's centre (overlap 0.185 m), moving at 1.0 m/cycle along +y.
  server = setup(env, [[0.2, -1.0], [0.0, 0.0]], vel=[[0.0, 1.0]])
  trace = run(env, server, idle_for(5, 1))
  # After moving the ball is at (0.2, 0): split to 0.1925 m either side of (0.1, 0).
  np.testing.assert_allclose(trace[0][0][0], [0.1 + 0.1925, 0.0], atol=TOL)
  np.testing.assert_allclose(trace[0][0][1], [0.1 - 0.1925, 0.0], atol=TOL)
  np.testing.assert_allclose(trace[0][1][0], [0.0, BOUNCE * BALL_DECAY], atol=TOL)
  np.testing.assert_allclose(trace[0][1][1], [0.0, 0.0], atol=TOL)
  assert env.physics.collisions == 2


def test_an_object_in_two_pairs_moves_to_the_mean_of_its_splits():
  env = field()
  # Keeper 1 between keepers 0 and 2, 0.5 m from each on a line.  Pass 1 splits each pair to
  # 0.3 m either side of its midpoint (±0.25): the outer two go to ±0.55, and keeper 1 to the
  # mean of +0.05 and −0.05, 0.  The pairs are then 0.55 m apart and still overlap; each pass
  # halves the shortfall, so after the tenth the outer two stand at ±(0.6 − 0.05 / 2^9).
  server = setup(env, [[0.0, 30.0], [-0.5, 0.0], [0.0, 0.0], [0.5, 0.0]])
  trace = run(env, server, idle_for(5, 1))
  edge = 0.6 - 0.05 / 2 ** 9
  np.testing.assert_allclose(trace[0][0][1:4, 0], [-edge, 0.0, edge], atol=TOL)
  np.testing.assert_allclose(trace[0][0][1:4, 1], 0.0, atol=TOL)
  assert env.physics.collisions == 3


def test_only_objects_that_collided_bounce():
  env = field()
  server = setup(env, [[5.0, 5.0], [0.0, 0.0], [0.5, 0.0], [-5.0, 0.0]],
                 vel=[[1.0, 0.0], [0.1, 0.0], [-0.1, 0.0], [0.2, 0.1]])
  trace = run(env, server, idle_for(5, 1))
  v = trace[0][1]
  np.testing.assert_allclose(v[1], [BOUNCE * PLAYER_DECAY * 0.1, 0.0], atol=TOL)
  np.testing.assert_allclose(v[2], [-BOUNCE * PLAYER_DECAY * 0.1, 0.0], atol=TOL)
  np.testing.assert_allclose(v[0], [BALL_DECAY, 0.0], atol=TOL)
  np.testing.assert_allclose(v[3], [0.2 * PLAYER_DECAY, 0.1 * PLAYER_DECAY], atol=TOL)


def test_players_only_just_apart_do_not_collide():
  env = field()
  server = setup(env, [[0.385 + 1e-6, 10.0], [0.0, 0.0], [0.6 + 1e-6, 0.0], [0.0, 10.0]])
  run(env, server, idle_for(5, 3))
  assert env.physics.collisions == 0
  np.testing.assert_array_equal(env.physics.positions()[:4],
                                [[0.385 + 1e-6, 10.0], [0.0, 0.0], [0.6 + 1e-6, 0.0], [0.0, 10.0]])


def test_a_pile_needs_more_than_ten_passes_and_stops_at_ten():
  env = field(keepers=6, takers=5)
  # Eleven players on one spot's line, 0.05 m apart: ten passes leave overlaps behind.
  pos = np.vstack([[0.0, 30.0], [[0.05 * i, 0.0] for i in range(11)]])
  server = setup(env, pos)
  touching, apart = outcomes(server, tasks.no_op(11))
  assert same(touching, apart)                 # not a borderline case
  run(env, server, [tasks.no_op(11)])
  x = np.sort(env.physics.positions()[1:, 0])
  assert np.diff(x).min() < 0.6 - 1e-3         # still overlapping after ten passes
  assert env.physics.collisions == 11
  # The next cycle goes on splitting them.
  run(env, server, idle_for(11, 5))


def test_a_running_crowd_matches_the_transcription():
  env = field(keepers=4, takers=3)
  rng = np.random.default_rng(3)
  pos = np.vstack([[0.0, 0.0], rng.uniform(-1.5, 1.5, (7, 2))])
  headings = np.arctan2(-pos[1:, 1], -pos[1:, 0])              # everyone runs at the middle
  setup(env, pos, heading=headings)
  action = act(7, **{f"p{i}": (DASH, 1.0) for i in range(7)})
  compared = 0
  for _ in range(20):
    # Each cycle from the env's state; borderline cycles are skipped (see `outcomes`).
    touching, apart = outcomes(Server.of(env), action)
    env.task.referee.reset()
    env.step(action)
    if same(touching, apart):
      assert same(env, touching)
      compared += 1
  assert compared >= 10
  # They stay packed: no two players end much closer than touching.
  p = env.physics.positions()[1:]
  d = np.hypot(*(p[:, None] - p[None]).transpose(2, 0, 1))[np.triu_indices(7, 1)]
  assert d.min() > 0.3 and math.isfinite(d.max())


@pytest.mark.parametrize("distance", [0.61, 0.9, 1.19])
def test_a_taker_dashing_at_a_touching_keeper_pushes_him(distance):
  env = field()
  server = setup(env, [[0.0, 30.0], [distance, 0.0], [9, 9], [-9, 9], [0.0, 0.0]])
  trace = run(env, server, [act(5, p3=(DASH, 1.0))] * 20)
  np.testing.assert_allclose(np.diff([pos[1, 0] for pos, _, _ in trace])[5:], 0.3 / 1.04,
                             atol=1e-5)
