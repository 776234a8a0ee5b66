"""The takers' strategies (`taker.TAKERS`) in constructed situations and whole episodes."""

import math

import numpy as np
import pytest

from conftest import DASH, KICK, TURN, idle, place
from keepaway_mj import tasks
from keepaway_mj.decisions import policies
from keepaway_mj.decisions.policy_space import Team
from keepaway_mj.play.runner import Recorder, Runner
from keepaway_mj.skills import FACE_BALL, GOTOBALL, HOLD, taker
from test_skills import C, KICKABLE, fresh_chase, true_state

def taker_situation():
  """Taker 0 at the origin with the ball kickable on its left, taker 1 3 m off facing away,
  keeper 0 2.5 m off, the other keepers far."""
  env = tasks.load(noise=False, seed=0)
  env.reset()
  positions = np.array([[-0.2, 0.6], [-2.5, 0.5], [-8.0, 8.0], [8.0, -8.0], [0.0, 0.0],
                        [0.0, 3.0]])
  place(env, positions, np.zeros((6, 2)), [0.0, 0.0, 0.0, 0.0, math.pi / 2], np.zeros(5))
  return env


def takers_rows(env, strategy="framework-2005", direct=False):
  """Both takers' rows and skills by `strategy`, through `taker.play` (or called `direct`ly)."""
  pos, vel, head = true_state(env)
  necks = env.physics.necks()
  facing = np.concatenate([[0.0], head])      # every body direction, as exact vision sees it
  conf = np.ones(len(pos))                    # everything seen this cycle
  rows, skills = np.zeros((2, 4)), []
  chases = np.array([fresh_chase(), fresh_chase()])
  for j in range(2):
    me = 4 + j
    if direct:
      speed = math.hypot(*vel[me])
      skills.append(taker.TAKERS[strategy](me, pos, vel, facing, conf, head[me - 1],
                                           necks[me - 1], 3, speed, chases[j], C, rows[j]))
    else:
      skills.append(taker.play(taker.number(strategy), me, pos, vel, facing, conf, head[me - 1],
                               necks[me - 1], 3, chases[j], C, rows[j]))
  return rows, skills


def test_the_2001_takers_both_go_to_the_ball():
  env = taker_situation()
  rows, skills = takers_rows(env, "paper-2001")
  # The second taker does not wait for its teammate, where the 2005 rule only faces
  # the ball: 2.4 m off with the ball behind it, it dashes backward to it.
  assert skills == [HOLD, GOTOBALL]
  assert rows[0, 0] == KICK and rows[1, 0] == DASH and rows[1, 1] < 0
  before = np.hypot(*(env.physics.positions()[5] - env.physics.positions()[0]))
  action = idle(env)
  for k, key in enumerate(("command", "power", "direction", "neck")):
    action[key][4] = rows[1, k]
  env.step(action)
  assert np.hypot(*(env.physics.positions()[5] - env.physics.positions()[0])) < before - 0.2


def test_taker_strategies_are_registered_and_chosen_by_name():
  # The framework's own takers are the default; the paper's are offered beside them.
  assert {"paper-2001", "framework-2005"} <= set(taker.TAKERS)
  assert taker.DEFAULT == "framework-2005"
  # `play` dispatches each number to the strategy registered in that place.
  env = taker_situation()
  for name in taker.TAKERS:
    direct, played = takers_rows(env, name, direct=True), takers_rows(env, name)
    assert direct[1] == played[1] and np.array_equal(direct[0], played[0])
  with pytest.raises(ValueError, match="unknown taker strategy 'zone'"):
    Team(3, 2, 20.0, policies.Hold(3, 2), takers_strategy="zone")


def test_the_nearest_taker_holds_the_ball_at_0_595_m_and_the_other_turns_to_it():
  env = taker_situation()
  rows, skills = takers_rows(env)
  assert skills == [HOLD, FACE_BALL]
  assert rows[0, 0] == KICK and rows[1, 0] == TURN
  action = idle(env)
  for j in range(2):
    for k, key in enumerate(("command", "power", "direction", "neck")):
      action[key][3 + j] = rows[j, k]
  env.step(action)
  pos, head = env.physics.positions(), env.physics.headings()
  # holdBall(0.3): the ball 0.595 m from the taker, away from the keeper nearest the ball and
  # turned 45° clockwise, since that keeper's body (facing +x) is turned anticlockwise of the
  # line from it to the taker.
  away = math.atan2(*(pos[4] - pos[1])[::-1])
  spot = pos[4] + C["taker_hold_distance"] * np.array([math.cos(away - math.pi / 4),
                                                        math.sin(away - math.pi / 4)])
  np.testing.assert_allclose(pos[0], spot, atol=1e-9)
  # The second taker now faces the ball as it was (a turn at rest reaches any angle).
  assert head[4] == pytest.approx(math.atan2(0.6 - 3.0, -0.2 - 0.0), abs=1e-9)
  assert pos[5] == pytest.approx([0.0, 3.0])


def test_the_second_taker_goes_for_the_ball_when_a_keeper_is_nearer_it_than_its_teammate():
  # KeepawayPlayer.cc `taker`: the second taker only turns to the ball when the player
  # nearest the ball, of either side, is the other taker within kicking range.  Here the
  # ball is kickable for taker 0 (0.63 m) but keeper 0 is nearer it (0.45 m): taker 1 goes
  # for the ball.
  env = taker_situation()
  positions = np.array([[-0.2, 0.6], [-0.2, 1.05], [-8.0, 8.0], [8.0, -8.0], [0.0, 0.0],
                        [0.0, 3.0]])
  place(env, positions, np.zeros((6, 2)), [0.0, 0.0, 0.0, 0.0, math.pi / 2], np.zeros(5))
  rows, skills = takers_rows(env)
  assert skills == [HOLD, GOTOBALL]
  # With the keeper farther from the ball than taker 0, taker 1 only faces the ball.
  positions[1] = [-0.2, 1.6]
  place(env, positions, np.zeros((6, 2)), [0.0, 0.0, 0.0, 0.0, math.pi / 2], np.zeros(5))
  rows, skills = takers_rows(env)
  assert skills == [HOLD, FACE_BALL]


def test_takers_never_both_hold_the_ball():
  class Count(Recorder):
    cycles = both_near = both_hold = 0

    def on_cycle(self, runner):
      pos = runner.env.physics.positions()
      self.cycles += 1
      self.both_near += np.all(np.hypot(*(pos[4:] - pos[0]).T) <= KICKABLE)
      self.both_hold += np.sum(runner.team.modes[3:] == HOLD) > 1

  count = Count()
  Runner(tasks.load(seed=8), Team(3, 2, 20.0, policies.make("hand", 3, 2, seed=0)),
         [count]).run(20)
  assert count.both_hold == 0
  # The second taker stands off: both on the ball in 1.1% of 1848 cycles (seed 8).
  assert count.both_near < 0.02 * count.cycles
