"""Figure 2: decision steps only with the ball, and one decision per (multi-kick) pass."""

import numpy as np

from conftest import place
from keepaway_mj import params, tasks
from keepaway_mj.decisions import policies
from keepaway_mj.decisions.policies import DecisionPolicy
from keepaway_mj.decisions.policy_space import Team
from keepaway_mj.experiments.runner import Recorder, Runner
from keepaway_mj.skills import GETOPEN, GOTOBALL


class AlwaysPass(DecisionPolicy):
  def __init__(self):
    self.calls = []

  def decide(self, state, forward, cycle):
    self.calls.append((forward, cycle))
    return 1


class Possession(Recorder):
  """Checks every decision against the true state: the deciding forward has the ball kickable."""

  def __init__(self):
    self.decisions = 0

  def on_decision(self, runner, decision):
    pos = runner.env.physics.positions()
    assert np.hypot(*(pos[decision.forward + 1] - pos[0])) <= params.KICKABLE_RADIUS
    self.decisions += 1


def test_decision_steps_happen_only_when_a_forward_has_the_ball():
  for name in ("hand", "random"):
    env = tasks.load(seed=5)
    check = Possession()
    Runner(env, Team(3, 2, 20.0, policies.make(name, 3, 2, seed=1)), [check]).run(10)
    assert check.decisions > 20


def test_a_multi_kick_pass_is_one_decision():
  env = tasks.load(noise=False, seed=0)
  env.reset()
  policy = AlwaysPass()
  team = Team(3, 2, 20.0, policy)
  # The ball is on the far side of keeper 0 from its nearest teammate, so the pass must
  # first take the ball round the body: at least two kicks.
  positions = np.array([[0.7, 0.0], [0.0, 0.0], [-8.0, 0.0], [9.0, 9.0], [9.0, -9.0],
                        [9.5, -8.0]])
  place(env, positions, np.zeros((6, 2)), np.zeros(5))
  step = env.step(np.zeros((5, 5)))
  team.reset()
  kicks = 0
  while len(policy.calls) < 2:
    commands, decisions = team.act(step.observation, env.task.cycle)
    kicks += np.hypot(*commands[0, 2:4]) > 1e-6
    step = env.step(commands)
    assert not step.last()
  forwards = [f for f, _ in policy.calls]
  assert forwards[:2] == [0, 1]               # one decision by the passer, then the receiver's
  assert kicks >= 2
  assert env.physics.positions()[0, 0] < -3.0   # the ball went to keeper 1


def test_one_forward_goes_to_the_ball_and_the_others_get_open():
  env = tasks.load(noise=False, seed=0)
  env.reset()
  team = Team(3, 2, 20.0, policies.Hold(3, 2))
  positions = np.array([[0.0, 0.0], [3.0, 0.0], [-6.0, 0.0], [0.0, 8.0], [9.0, 9.0],
                        [9.0, -9.0]])
  place(env, positions, np.zeros((6, 2)), np.zeros(5))
  step = env.step(np.zeros((5, 5)))
  team.act(step.observation, env.task.cycle)
  assert team.modes[:3].tolist() == [GOTOBALL, GETOPEN, GETOPEN]
  assert team.modes[3:].tolist() == [GOTOBALL, GOTOBALL]


def test_a_policy_returning_a_bad_action_is_reported():
  class Bad(DecisionPolicy):
    def decide(self, state, forward, cycle):
      return 7

  env = tasks.load(seed=0)
  try:
    Runner(env, Team(3, 2, 20.0, Bad())).run(1)
  except ValueError as e:
    assert "Bad" in str(e) and "7" in str(e)
  else:
    raise AssertionError("a bad action must raise")
