"""The coach: corner starts, headings carried over, the out rule, the taken counter, rewards."""

import math

import numpy as np
import pytest

from conftest import TURN, idle, place, spread_out
from keepaway_mj import params, tasks
from keepaway_mj.tasks.coach import CornerStart

# The keepers' corners in rotation order, then the takers' corner.
KEEPER_CORNERS = np.array([(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0)])
TAKER_CORNER = np.array((-1.0, 1.0))


def inset(point, corner, half):
  """How far `point` lies in from `corner` (a sign pair) along each axis."""
  return half - np.asarray(corner) * point


def keeper_slot(point, half, jitter, centre):
  """0, 1, 2 for the keeper corner whose jitter square holds `point`, 3 for the centre square."""
  for c, corner in enumerate(KEEPER_CORNERS):
    d = inset(point, corner, half)
    if np.all(d >= -1e-9) and np.all(d <= jitter + 1e-9):
      return c
  if np.all(np.abs(point) <= centre + 1e-9):
    return 3
  return None


@pytest.mark.parametrize("name,keepers,takers,region", [("keepaway_3v2", 3, 2, 20.0),
                                                        ("keepaway_4v3", 4, 3, 25.0)])
def test_start_positions_follow_the_referee_scaled(name, keepers, takers, region):
  env = tasks.load(name, seed=11)
  half, scale = region / 2, region / 20.0
  jitter, centre = 3.0 * scale, 1.0 * scale
  rotations, insets, centres = set(), [], []
  for _ in range(300):
    env.reset()
    pos = env.physics.positions()
    np.testing.assert_array_equal(env.physics.velocities(), 0.0)
    # The ball exactly 4 m (scaled) in from (−,−), at rest.
    np.testing.assert_allclose(pos[0], [-half + 4.0 * scale] * 2, atol=1e-12)
    slots = [keeper_slot(p, half, jitter, centre) for p in pos[1:1 + keepers]]
    assert None not in slots
    # Keepers rotate through the slots from a random first one: (start + i) mod K.
    start = slots[0]
    assert slots == [(start + i) % keepers for i in range(keepers)]
    rotations.add(start)
    for p, slot in zip(pos[1:1 + keepers], slots):
      if slot < 3:
        insets.append(inset(p, KEEPER_CORNERS[slot], half))
      else:
        centres.append(p)
    for p in pos[1 + keepers:]:
      d = inset(p, TAKER_CORNER, half)
      assert np.all(d >= -1e-9) and np.all(d <= jitter + 1e-9)
      insets.append(d)
  assert rotations == set(range(keepers))                      # every rotation occurs
  insets = np.concatenate(insets)
  assert insets.min() < 0.02 * jitter and insets.max() > 0.98 * jitter   # 0–3 m, filled
  assert np.mean(insets) == pytest.approx(jitter / 2, rel=0.05)
  if keepers > 3:
    centres = np.array(centres)
    assert centres.min() < -0.95 * centre and centres.max() > 0.95 * centre


def server_start(rng, keepers, takers, region):
  """The referee's reset as the server writes it: one uniform draw pair per player, in order."""
  half, scale = region / 2, region / 20.0
  positions = [KEEPER_CORNERS[0] * (half - 4.0 * scale)]
  turn = int(rng.integers(keepers))
  for _ in range(keepers):
    if turn < 3:
      positions.append(KEEPER_CORNERS[turn] * (half - rng.uniform(0.0, 3.0 * scale, 2)))
    else:
      positions.append(rng.uniform(-1.0, 1.0, 2) * 1.0 * scale)
    turn = (turn + 1) % keepers
  for _ in range(takers):
    positions.append(TAKER_CORNER * (half - rng.uniform(0.0, 3.0 * scale, 2)))
  return np.array(positions)


@pytest.mark.parametrize("keepers,takers,region", [(3, 2, 20.0), (4, 3, 25.0), (5, 4, 30.0)])
def test_the_start_takes_the_servers_draws_in_the_servers_order(keepers, takers, region):
  # The coach draws all players' offsets at once; the numbers must stay the per-player ones.
  start = CornerStart(keepers, takers, region)
  ours, theirs = np.random.default_rng(11), np.random.default_rng(11)
  for _ in range(30):
    assert np.array_equal(start(ours), server_start(theirs, keepers, takers, region))
  assert ours.bit_generator.state == theirs.bit_generator.state


def test_extra_keepers_in_5v4_start_near_the_centre():
  env = tasks.load("keepaway_5v4", seed=5)
  scale = 30.0 / 20.0
  for _ in range(50):
    env.reset()
    pos = env.physics.positions()[1:6]
    slots = [keeper_slot(p, 15.0, 3.0 * scale, 1.0 * scale) for p in pos]
    assert sorted(slots) == [0, 1, 2, 3, 3]


def test_two_keepers_take_two_consecutive_corners():
  env = tasks.load(keepers=2, takers=1, seed=4)
  seen = set()
  for _ in range(50):
    env.reset()
    pos = env.physics.positions()
    slots = [keeper_slot(p, 10.0, 3.0, 1.0) for p in pos[1:3]]
    assert slots in ([0, 1], [1, 0])
    seen.add(tuple(slots))
  assert len(seen) == 2


def test_headings_start_facing_each_other_and_carry_over_between_episodes():
  env = tasks.load(seed=3, noise=False, time_limit=0.5)
  env.reset()
  np.testing.assert_allclose(np.cos(env.physics.headings()), [1, 1, 1, -1, -1])
  action = idle(env)
  action["command"][:] = TURN
  action["direction"][:] = [0.1, -0.2, 0.3, 0.05, 0.5]
  action["neck"][:] = [0.2, -0.1, 0.0, 0.3, -0.3]
  for _ in range(5):
    step = env.step(action)
  assert step.last()
  headings, necks = env.physics.headings().copy(), env.physics.necks().copy()
  assert np.abs(necks).max() > 0.5
  first = env.step(action)                  # the resetting step
  assert first.first()
  np.testing.assert_array_equal(env.physics.headings(), headings)
  np.testing.assert_array_equal(env.physics.necks(), necks)
  np.testing.assert_array_equal(first.observation["self_heading"], headings)
  np.testing.assert_array_equal(first.observation["self_neck"], necks)
  env.reset()
  np.testing.assert_array_equal(env.physics.headings(), headings)
  np.testing.assert_array_equal(env.physics.velocities(), 0.0)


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


def hold_still(env, keeper_near, taker_near, distance=1.0):
  """Places keeper_0 and/or taker_0 `distance` from the resting ball (others far), steps once."""
  positions = np.vstack([[0.0, 0.0], spread_out(5)])
  if keeper_near:
    positions[1] = [-distance, 0.0]
  if taker_near:
    positions[4] = [distance, 0.0]
  place(env, positions, np.zeros((6, 2)))
  return env.step(idle(env))


def test_taken_ends_the_cycle_after_the_counter_reaches_4(quiet_env):
  env = quiet_env
  referee = env.task.referee
  for expected in (1, 2, 3, 4):
    step = hold_still(env, keeper_near=False, taker_near=True)
    assert referee.taken_counter == expected and not step.last()
  # The counter is tested before it is updated: the fifth cycle ends it, whoever is near.
  step = hold_still(env, keeper_near=True, taker_near=False)
  assert step.last() and step.discount == 0.0 and env.task.end_reason == "taken"
  np.testing.assert_array_equal(step.reward, [-1, -1, -1, 1, 1])
  assert env.task.cycle == 5


def test_a_taker_standing_by_the_ball_ends_the_episode_in_cycle_5():
  """The hand-built scene, without resetting anything between cycles."""
  env = tasks.load(noise=False, seed=0)
  env.reset()
  positions = np.vstack([[0.0, 0.0], spread_out(5)])
  positions[5] = [0.6, 0.0]                 # taker_1 holds the resting ball
  place(env, positions, np.zeros((6, 2)))
  ends = [env.step(idle(env)).last() for _ in range(5)]
  assert ends == [False] * 4 + [True] and env.task.end_reason == "taken"


def test_taken_counter_holds_when_nobody_is_near_and_resets_for_a_keeper_alone(quiet_env):
  env = quiet_env
  referee = env.task.referee
  for _ in range(3):
    hold_still(env, False, True)
  for _ in range(5):                                   # nobody near: the counter holds
    assert not hold_still(env, False, False).last()
    assert referee.taken_counter == 3
  hold_still(env, True, True)                          # a taker near: it still rises
  assert referee.taken_counter == 4
  referee.taken_counter = 3
  hold_still(env, True, False)                         # a keeper alone: back to 0
  assert referee.taken_counter == 0
  for expected in (1, 2, 3, 4):
    step = hold_still(env, True, True)
    assert referee.taken_counter == expected and not step.last()
  step = hold_still(env, True, True)
  assert step.last() and env.task.end_reason == "taken"


def test_taken_range_is_strictly_within_the_kickable_radius(quiet_env):
  env = quiet_env
  referee = env.task.referee
  r = params.KICKABLE_RADIUS
  assert r == pytest.approx(params.PLAYER.radius + params.BALL.radius + params.KICK.kickable_margin)
  for distance, counted in ((r - 0.005, True), (np.nextafter(r, 0), True), (r, False),
                            (1.09, False)):
    referee.reset()
    hold_still(env, False, True, distance)
    assert referee.taken_counter == int(counted), distance


def test_out_is_judged_before_taken(quiet_env):
  env = quiet_env
  for _ in range(4):
    hold_still(env, False, True)
  positions = np.vstack([[0.0, 10.0], spread_out(5)])
  place(env, positions, np.zeros((6, 2)))
  assert env.step(idle(env)).last() and env.task.end_reason == "out"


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
  assert tasks.load(seed=0).task.config["time_limit"] is None
  assert math.isinf(tasks.load(seed=0).task.time_limit_cycles)
