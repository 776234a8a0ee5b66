"""Vision: the limited cone, the 3 m rule, quantisation, the see period, and full vision."""

import numpy as np
import pytest

from conftest import idle, place
from keepaway_mj import tasks
from keepaway_mj.tasks.vision import LimitedVision, quantise_distance, see_schedule


def quantised(d):
  return np.array([quantise_distance(x) for x in np.ravel(d)])


def first_see(positions, headings, velocities=None):
  """The observation from the see every agent gets at reset."""
  positions = np.asarray(positions, float)
  velocities = np.zeros_like(positions) if velocities is None else np.asarray(velocities, float)
  vision = LimitedVision(len(positions) - 1)
  return vision.reset(np.random.default_rng(0), positions, velocities, np.asarray(headings, float))


def test_behind_beyond_3_m_is_unseen_but_2_m_behind_is_seen():
  # Agent 0 at the origin faces +x; ball 4 m behind it, agent 1 2 m behind it.
  obs = first_see([[-4.0, 0.0], [0.0, 0.0], [-2.0, 0.0], [9.0, 0.5]], [0.0, 0.0, 0.0])
  assert not obs["visible"][0, 0]
  assert np.isinf(obs["age"][0, 0])
  assert obs["visible"][0, 2]
  assert obs["visible"][0, 3]                       # 9 m ahead, inside the cone
  assert obs["visible"][0, 1] and obs["age"][0, 1] == 0   # its own slot, exact


def test_the_cone_is_90_degrees_wide():
  # Objects 8 m away at 44° and 46° off the heading.
  at = lambda deg: 8.0 * np.array([np.cos(np.radians(deg)), np.sin(np.radians(deg))])
  obs = first_see([at(44.0), [0.0, 0.0], at(-46.0), at(-44.0)], [0.0, 3.0, 3.0])
  assert obs["visible"][0].tolist() == [True, True, False, True]


def test_quantisation_error_grows_with_distance():
  rng = np.random.default_rng(1)
  errors = {}
  for lo, hi in ((1, 3), (5, 8), (12, 16), (20, 28)):
    d = rng.uniform(lo, hi, 5000)
    errors[lo] = np.abs(quantised(d) - d).mean()
  assert errors[1] < errors[5] < errors[12] < errors[20]
  # ln(d) is rounded to 0.1, so the relative error is at most about e^0.05 − 1 ≈ 5%.
  d = np.linspace(4, 28, 1000)
  assert np.max(np.abs(quantised(d) / d - 1)) < 0.06


def test_perceived_positions_carry_that_error():
  rng = np.random.default_rng(2)
  near, far = [], []
  for _ in range(300):
    r_near, r_far = rng.uniform(3.5, 5), rng.uniform(18, 25)
    a, b = rng.uniform(-0.7, 0.7, 2)
    positions = [[r_near * np.cos(a), r_near * np.sin(a)], [0.0, 0.0],
                 [r_far * np.cos(b), r_far * np.sin(b)]]
    obs = first_see(positions, [0.0, np.pi])
    near.append(np.hypot(*(obs["position"][0, 0] - positions[0])))
    far.append(np.hypot(*(obs["position"][0, 2] - positions[2])))
  assert np.mean(far) > 3 * np.mean(near)
  assert np.mean(near) > 0


def test_directions_are_rounded_to_one_degree():
  r = 10.0
  positions = [[r * np.cos(np.radians(10.3)), r * np.sin(np.radians(10.3))], [0.0, 0.0],
               [20.0, 20.0]]
  obs = first_see(positions, [0.0, 0.0])
  seen = obs["position"][0, 0]
  assert np.degrees(np.arctan2(seen[1], seen[0])) == pytest.approx(10.0, abs=1e-9)


def test_sees_come_every_1_5_cycles_on_average():
  for phase in (0, 50, 100):
    schedule = see_schedule(np.array([phase]))
    assert schedule.sum() == 2                  # two sees in every three cycles
  env = tasks.load("keepaway_3v2_limited", noise=False, seed=7)
  env.reset()
  # Everyone within 3 m of everyone, so each see shows every object.
  positions = np.array([[0.0, 0.0], [1.2, 0], [-1.2, 0], [0, 1.2], [0, -1.2], [0.9, 0.9]])
  place(env, positions, np.zeros((6, 2)))
  sees = np.zeros(5)
  cycles = 300
  for _ in range(cycles):
    obs = env.step(idle(env)).observation
    sees += obs["visible"][:, 0]
  np.testing.assert_allclose(cycles / sees, 1.5, atol=0.01)


def test_unseen_objects_keep_their_last_perception_and_age():
  env = tasks.load("keepaway_3v2_limited", noise=False, seed=7)
  env.reset()
  positions = np.array([[0.0, 0.0], [1.2, 0], [-1.2, 0], [0, 1.2], [0, -1.2], [0.9, 0.9]])
  place(env, positions, np.zeros((6, 2)))
  for _ in range(3):
    obs = env.step(idle(env)).observation
  # Keeper 0 turns its back on the ball and walks away: the ball drops out of sight.
  place(env, headings=[np.pi, 0, 0, 0, 0])
  positions[1] = [-8.0, 0.0]
  place(env, positions)
  last = obs["position"][0, 0].copy()
  ages = []
  for _ in range(6):
    obs = env.step(idle(env)).observation
    ages.append(obs["age"][0, 0])
  assert ages == sorted(ages) and ages[-1] >= 5
  np.testing.assert_allclose(obs["position"][0, 0], last)


def test_full_vision_is_exact_every_cycle():
  env = tasks.load(seed=3)
  env.reset()
  for _ in range(5):
    obs = env.step(np.random.default_rng(0).uniform(-1, 1, (5, 5))).observation
    truth = env.physics.positions()
    for agent in range(5):
      np.testing.assert_array_equal(obs["position"][agent], truth)
      np.testing.assert_array_equal(obs["velocity"][agent], env.physics.velocities())
    assert obs["visible"].all() and not obs["age"].any()
    np.testing.assert_array_equal(obs["self_heading"], env.physics.headings())


@pytest.mark.parametrize("name", ["keepaway_3v2", "keepaway_3v2_limited", "keepaway_4v3"])
def test_observation_spec_describes_the_observation_exactly(name):
  env = tasks.load(name, seed=0)
  spec = env.observation_spec()
  for step in [env.reset(), env.step(idle(env)), env.step(idle(env))]:
    assert list(step.observation) == list(spec)
    for key, value in step.observation.items():
      assert value.shape == spec[key].shape and value.dtype == spec[key].dtype, key
  agents = env.task.players
  assert spec["position"].shape == (agents, agents + 1, 2)
