"""State variables on hand-placed configurations, checked against values worked out by hand."""

import math

import numpy as np
import pytest

from keepaway_mj import tasks
from keepaway_mj.decisions import state_variables
from keepaway_mj.decisions.policies import DecisionPolicy
from keepaway_mj.decisions.policy_space import Team
from keepaway_mj.play.runner import Recorder, Runner


def test_3v2_by_hand():
  # K1 (2,0), K2 (5,4), K3 (−4,0), T1 (3,1), T2 (2,−5); objects listed out of order on purpose.
  pos = np.array([[0.0, 0.0],                                  # ball (unused)
                  [-4.0, 0.0], [2.0, 0.0], [5.0, 4.0],         # keepers: K3, K1, K2
                  [2.0, -5.0], [3.0, 1.0]])                    # takers: T2, T1
  s, mates = state_variables.state_variables(pos, 2, 3)
  expected = [
      2.0,                     # dist(K1,C)
      5.0, 6.0,                # dist(K1,K2), dist(K1,K3)
      math.sqrt(2), 5.0,       # dist(K1,T1), dist(K1,T2)
      math.sqrt(41), 4.0,      # dist(K2,C), dist(K3,C)
      math.sqrt(10), math.sqrt(29),      # dist(T1,C), dist(T2,C)
      math.sqrt(13), math.sqrt(50),      # min dist(K2,T), min dist(K3,T)
      math.degrees(math.atan2(4, 3)) - 45.0,   # min ang(K2,K1,T): 53.13° − 45°
      90.0,                                    # min ang(K3,K1,T): 180° − 90°
  ]
  np.testing.assert_allclose(s, expected, atol=1e-12)
  assert mates.tolist() == [3, 1]             # nearest teammate first
  assert len(s) == state_variables.count(3, 2) == 13
  assert len(state_variables.names(3, 2)) == 13


def test_4v3_has_4k_plus_2t_minus_3_variables_in_order():
  pos = np.array([[0, 0], [0, 0], [1, 0], [0, 3], [-6, 0], [0, -1], [4, 4], [-2, 0]], float)
  s, mates = state_variables.state_variables(pos, 1, 4)
  assert len(s) == 4 * 4 + 2 * 3 - 3 == 19
  assert mates.tolist() == [2, 3, 4]
  np.testing.assert_allclose(s[1:4], [1, 3, 6])                 # dist(K1,Ki)
  np.testing.assert_allclose(s[4:7], [1, 2, math.sqrt(32)])     # dist(K1,Tj)
  np.testing.assert_allclose(s[13:16], [math.sqrt(2), math.sqrt(13), 4])   # min dist(Ki,T)
  np.testing.assert_allclose(s[16:19], [45, 45, 0], atol=1e-12)  # min ang(Ki,K1,T)


class Recording(DecisionPolicy):
  """Holds, and remembers the state it was given."""

  def __init__(self):
    self.states = []

  def decide(self, state, forward, cycle):
    return 0


class CoachCheck(Recorder):
  """At each decision, recomputes the state variables from the true state, as the coach does."""

  def __init__(self):
    self.pairs = []

  def on_decision(self, runner, decision):
    truth, _ = state_variables.state_variables(runner.env.physics.positions(),
                                               decision.forward + 1, runner.team.keepers)
    self.pairs.append((decision.state, truth))


def test_with_full_vision_a_forwards_variables_are_the_coachs():
  env = tasks.load(seed=2)
  check = CoachCheck()
  Runner(env, Team(3, 2, 20.0, Recording()), [check]).run(5)
  assert len(check.pairs) > 50
  for mine, truth in check.pairs:
    np.testing.assert_allclose(mine, truth, atol=1e-12)


@pytest.mark.parametrize("task,bound", [("keepaway_3v2_quantised", 1.0),
                                        ("keepaway_3v2_limited", 2.0)])
def test_with_imperfect_vision_they_are_only_estimates(task, bound):
  env = tasks.load(task, seed=2)
  check = CoachCheck()
  Runner(env, Team(3, 2, 20.0, Recording()), [check]).run(30)
  # Distances (the first nine variables) are quantised and extrapolated, but close (seed 2,
  # 30 episodes, the largest of the nine per decision: quantised median 0.80 m; in the 90°
  # cone 1.49 m, the takers long unseen and moved by the framework's dead reckoning, 0.25–0.5 m
  # a cycle along x).  Over 5 episodes the cone's median swung from 1.61 m (0.5.0) to 4.62 m
  # (0.6.0), where over 30 it is 1.36–1.49 m for seeds 2–4.
  errors = np.array([np.abs(m[:9] - t[:9]).max() for m, t in check.pairs])
  assert errors.max() > 0.05
  assert np.median(errors) < bound
