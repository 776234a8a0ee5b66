"""The coach: corner starts, the out rule, the taken counter, rewards and discounts."""

import numpy as np
import pytest

from conftest import idle, place, spread_out
from keepaway_mj import params, tasks
from keepaway_mj.tasks.coach import CORNERS


def corner_of(point, half):
  """Index into CORNERS of the corner whose 3 m square holds `point`, or None."""
  for c, sign in enumerate(CORNERS):
    inset = half - sign * point            # metres in from that corner along each axis
    if np.all(inset >= -1e-9) and np.all(inset <= params.COACH.start_jitter + 1e-9):
      return c
  return None


def test_start_positions_obey_the_corner_rule_over_many_resets():
  env = tasks.load(seed=11)
  half = 10.0
  assignments = set()
  for _ in range(300):
    env.reset()
    pos = env.physics.positions()
    np.testing.assert_array_equal(env.physics.velocities(), 0.0)
    keeper_corners = [corner_of(p, half) for p in pos[1:4]]
    taker_corners = [corner_of(p, half) for p in pos[4:6]]
    assert None not in keeper_corners + taker_corners
    assert taker_corners[0] == taker_corners[1]              # both takers in one corner
    assert sorted(keeper_corners + [taker_corners[0]]) == [0, 1, 2, 3]  # one keeper per other corner
    # The ball is at rest 4 m in, along both axes, from one keeper's corner.
    ball_corner = corner_of(pos[0], half)
    assert ball_corner is None                                # 4 m in is outside every 3 m square
    insets = [half - CORNERS[c] * pos[0] for c in keeper_corners]
    assert any(np.allclose(i, params.COACH.ball_inset) for i in insets)
    assignments.add(tuple(keeper_corners))
  assert len(assignments) == 24                               # every assignment occurs


def test_jitter_covers_zero_to_three_metres():
  env = tasks.load(seed=2)
  insets = []
  for _ in range(300):
    env.reset()
    pos = env.physics.positions()[1:]
    insets.append(10.0 - np.abs(pos))
  insets = np.concatenate(insets)
  assert insets.min() >= 0.0 and insets.max() <= 3.0
  assert insets.min() < 0.05 and insets.max() > 2.95
  assert np.mean(insets) == pytest.approx(1.5, abs=0.1)


def test_extra_keepers_start_near_the_centre():
  env = tasks.load("keepaway_4v3", seed=5)
  for _ in range(50):
    env.reset()
    extra = env.physics.positions()[4]                        # keeper_3
    assert np.all(np.abs(extra) <= params.COACH.centre_jitter)
    takers = env.physics.positions()[5:8]
    assert np.all(np.abs(takers) >= 12.5 - 3.0 - 1e-9)


def test_two_keepers_take_two_of_the_three_free_corners():
  env = tasks.load(keepers=2, takers=1, seed=4)
  for _ in range(50):
    env.reset()
    pos = env.physics.positions()
    corners = [corner_of(p, 10.0) for p in pos[1:]]
    assert None not in corners and len(set(corners)) == 3


def test_an_out_ends_the_episode_with_discount_0(quiet_env):
  env = quiet_env
  positions = env.physics.positions()
  positions[0] = [9.0, 0.0]
  velocities = np.zeros((6, 2))
  velocities[0] = [1.5, 0.0]
  place(env, positions, velocities)
  step = env.step(idle(env))
  assert step.last() and step.discount == 0.0
  assert env.task.end_reason == "out"
  np.testing.assert_array_equal(step.reward, [-1, -1, -1, 1, 1])


def test_the_ball_on_the_line_is_out_but_just_inside_is_not(quiet_env):
  env = quiet_env
  positions = env.physics.positions()
  positions[0] = [0.0, -9.999]
  place(env, positions)
  assert not env.step(idle(env)).last()
  positions[0] = [0.0, -10.0]
  place(env, positions)
  assert env.step(idle(env)).last() and env.task.end_reason == "out"


def hold_still(env, keeper_near, taker_near):
  """Places keeper_0 and/or taker_0 1 m from the resting ball (others far), steps one cycle."""
  positions = np.vstack([[0.0, 0.0], spread_out(5)])
  if keeper_near:
    positions[1] = [-1.0, 0.0]
  if taker_near:
    positions[4] = [1.0, 0.0]
  place(env, positions, np.zeros((6, 2)))
  return env.step(idle(env))


def test_taken_counter_follows_the_referee_rule(quiet_env):
  env = quiet_env
  referee = env.task.referee
  for expected in (1, 2, 3):
    assert not hold_still(env, keeper_near=False, taker_near=True).last()
    assert referee.taken_counter == expected
  for _ in range(5):                                   # nobody near: the counter holds
    assert not hold_still(env, False, False).last()
    assert referee.taken_counter == 3
  hold_still(env, keeper_near=True, taker_near=True)   # a taker is near: it still rises
  assert referee.taken_counter == 4 and env.task.end_reason == "taken"


def test_taken_counter_resets_only_when_a_keeper_alone_is_near(quiet_env):
  env = quiet_env
  referee = env.task.referee
  for _ in range(3):
    hold_still(env, False, True)
  assert referee.taken_counter == 3
  hold_still(env, True, False)
  assert referee.taken_counter == 0
  for expected in (1, 2, 3):
    step = hold_still(env, True, True)
    assert referee.taken_counter == expected and not step.last()
  step = hold_still(env, True, True)
  assert step.last() and step.discount == 0.0 and env.task.end_reason == "taken"
  np.testing.assert_array_equal(step.reward, [-1, -1, -1, 1, 1])


def test_taken_range_is_the_kickable_radius(quiet_env):
  env = quiet_env
  referee = env.task.referee
  for distance, counted in ((1.08, True), (1.09, False)):
    referee.reset()
    positions = np.vstack([[0.0, 0.0], spread_out(5)])
    positions[4] = [distance, 0.0]
    place(env, positions, np.zeros((6, 2)))
    env.step(idle(env))
    assert referee.taken_counter == int(counted)


def test_time_limit_ends_with_discount_1_and_no_reward():
  env = tasks.load(noise=False, seed=0, time_limit=0.5)
  env.reset()
  positions = np.vstack([[0.0, 0.0], spread_out(5)])
  place(env, positions, np.zeros((6, 2)))
  steps = [env.step(idle(env)) for _ in range(5)]
  assert [s.last() for s in steps] == [False] * 4 + [True]
  assert steps[-1].discount == 1.0 and env.task.end_reason == "time"
  np.testing.assert_array_equal(steps[-1].reward, 0.0)
  assert all(s.discount == 1.0 for s in steps[:-1])
  assert env.step(idle(env)).first()
  assert env.task.end_reason is None and env.task.cycle == 0
