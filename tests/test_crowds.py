"""Crowded games played by the whole team: the server's speed caps hold every cycle.

The old game let the ball reach 3.85 m/cycle (cap 2.7) in 20 v 20 on 8 m.  Now 20 v 20
is refused (11 a side at most) and in 11 v 11 on 8 m, the most crowded game allowed, the
team's own play (kicks at full power into a crowd of takers) keeps the bound that
tests/test_calibration.py derives for random commands:
S_new ≤ decay·(1 + √2·r)·max(speed_max, S_old) for the ball, and for a player
decay·speed_max·(1 + √2·r) = 0.457 m/cycle every cycle.
"""

import math

import numpy as np
import pytest

from keepaway_mj import params, tasks
from keepaway_mj.decisions import policies
from keepaway_mj.decisions.policy_space import Team
from keepaway_mj.play.runner import Recorder, Runner

BALL, PLAYER = params.BALL, params.PLAYER


class SpeedCheck(Recorder):
  """Checks every cycle's stored speeds against the server's bounds."""

  def __init__(self):
    self.stored_ball, self.fastest_ball, self.cycles = 0.0, 0.0, 0

  def on_cycle(self, runner):
    speed = np.hypot(*runner.env.physics.velocities().T)
    ball_bound = BALL.decay * (1 + math.sqrt(2) * BALL.rand) * max(BALL.speed_max,
                                                                  self.stored_ball)
    assert speed[0] <= ball_bound + 1e-12, (runner.task.cycle, speed[0])
    player_bound = PLAYER.decay * PLAYER.speed_max * (1 + math.sqrt(2) * PLAYER.rand)
    assert np.all(speed[1:] <= player_bound + 1e-12), (runner.task.cycle, speed[1:].max())
    self.stored_ball, self.fastest_ball = speed[0], max(self.fastest_ball, speed[0])
    self.cycles += 1

  def on_episode_end(self, runner, end):
    self.stored_ball = 0.0          # the coach puts the ball at rest


@pytest.mark.parametrize("policy", ["random", "hand"])
def test_speed_caps_hold_when_the_team_plays_eleven_a_side_on_8m(policy):
  env = tasks.load(keepers=11, takers=11, region=8.0, seed=4)
  check = SpeedCheck()
  Runner(env, Team(11, 11, 8.0, policies.make(policy, 11, 11, seed=4)), [check]).run(150)
  assert check.cycles > 1000
  assert check.fastest_ball > 0.9 * BALL.decay * BALL.speed_max     # full-power kicks happened


def test_twenty_a_side_is_refused():
  with pytest.raises(ValueError, match="keepers"):
    tasks.load(keepers=20, takers=20, region=8.0)
  with pytest.raises(ValueError, match="takers"):
    tasks.load(keepers=11, takers=20, region=8.0)
