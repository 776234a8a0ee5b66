"""dm_env's own conformance suite on the default, limited-vision and 4v3 tasks."""

from absl.testing import absltest
from dm_env import test_utils
import numpy as np

from keepaway_mj import tasks


class _KeepawayConformance(test_utils.EnvironmentTestMixin):
  """Runs episodes to their end: everyone runs at the ball and kicks it toward +x."""

  def make_object_under_test(self):
    return tasks.load(seed=0)

  def make_action_sequence(self):
    env = self.environment
    for _ in range(400):
      pos = env.physics.positions()
      action = np.zeros((env.task.players, 5))
      to_ball = pos[0] - pos[1:]
      action[:, :2] = to_ball / np.maximum(np.linalg.norm(to_ball, axis=1, keepdims=True), 1e-9)
      action[:, 2] = 1.0
      yield action


class DefaultTaskTest(_KeepawayConformance, absltest.TestCase):
  pass


class LimitedVisionTaskTest(_KeepawayConformance, absltest.TestCase):

  def make_object_under_test(self):
    return tasks.load("keepaway_3v2_limited", seed=0)


class FourVersusThreeTest(_KeepawayConformance, absltest.TestCase):

  def make_object_under_test(self):
    return tasks.load(keepers=4, takers=3, region=25.0, seed=0)


class EpisodesEndTest(absltest.TestCase):

  def test_the_conformance_action_sequence_reaches_an_end(self):
    case = DefaultTaskTest("test_reset")
    case.object_under_test = tasks.load(seed=0)
    case.environment.reset()
    ends = [case.environment.step(a).last() for a in case.make_action_sequence()]
    self.assertTrue(any(ends))
