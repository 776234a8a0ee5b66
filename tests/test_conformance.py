"""dm_env's own conformance suite on every task in `tasks.TASKS`."""

import math

from absl.testing import absltest
from dm_env import test_utils
import numpy as np

from keepaway_mj import params, tasks


def chase_and_kick(env):
  """One valid action: each player kicks the ball toward +x if it can, else turns toward the
  ball when it is over 10° off the body, else dashes at it."""
  pos, heading = env.physics.positions(), env.physics.headings()
  speed = np.hypot(*env.physics.velocities()[1:].T)
  n = env.task.players
  action = tasks.no_op(n)
  to_ball = pos[0] - pos[1:]
  off = (np.arctan2(to_ball[:, 1], to_ball[:, 0]) - heading + np.pi) % (2 * np.pi) - np.pi
  for i in range(n):
    if np.hypot(*to_ball[i]) <= params.KICKABLE_RADIUS:
      action["command"][i] = 3
      action["power"][i] = 1.0
      action["direction"][i] = ((-heading[i] + np.pi) % (2 * np.pi) - np.pi) / np.pi
    elif abs(off[i]) > math.radians(10):
      action["command"][i] = 2
      action["direction"][i] = np.clip(off[i] * (1 + 5 * speed[i]) / np.pi, -1, 1)
    else:
      action["command"][i] = 1
      action["power"][i] = 1.0
    action["neck"][i] = -env.physics.necks()[i] / np.pi       # look along the body
  return action


class _KeepawayConformance(test_utils.EnvironmentTestMixin):
  """Runs episodes to their end: everyone runs at the ball and kicks it toward +x."""

  task = "keepaway_3v2"

  def make_object_under_test(self):
    return tasks.load(self.task, seed=0)

  def make_action_sequence(self):
    spec = self.environment.action_spec()
    for _ in range(400):
      action = chase_and_kick(self.environment)
      for key, value in action.items():
        spec[key].validate(value)
      yield action


for _name in tasks.TASKS:
  _cls = type(f"Conformance_{_name}", (_KeepawayConformance, absltest.TestCase),
              {"task": _name})
  globals()[_cls.__name__] = _cls
del _cls


class EpisodesEndTest(absltest.TestCase):

  def test_the_conformance_action_sequence_reaches_an_end_on_every_task(self):
    for name in tasks.TASKS:
      case = _KeepawayConformance()
      case.object_under_test = tasks.load(name, seed=0)
      case.environment.reset()
      ends = [case.environment.step(a).last() for a in case.make_action_sequence()]
      self.assertGreaterEqual(sum(ends), 2, name)

  def test_every_task_loads_with_its_configuration(self):
    for name in tasks.TASKS:
      config = tasks.load(name, seed=0).task.config
      for key, value in tasks.TASKS[name].items():
        self.assertEqual(config[key], value, name)
