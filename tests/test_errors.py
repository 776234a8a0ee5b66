"""Bad input raises ValueError naming the problem, before any physics runs."""

import math

import numpy as np
import pytest

from conftest import idle
from keepaway_mj import tasks


@pytest.mark.parametrize("name,overrides,word", [
    ("keepaway_9v9", {}, "keepaway_9v9"),
    ("keepaway_3v2", {"keeper": 3}, "keeper"),
    ("keepaway_3v2", {"keepers": 1}, "keepers"),
    ("keepaway_3v2", {"takers": 0}, "takers"),
    ("keepaway_3v2", {"region": -3}, "region"),
    ("keepaway_3v2", {"region": float("nan")}, "region"),
    ("keepaway_3v2", {"vision": "x-ray"}, "vision"),
    ("keepaway_3v2", {"noise": "yes"}, "noise"),
    ("keepaway_3v2", {"seed": -1}, "seed"),
    ("keepaway_3v2", {"seed": 1.5}, "seed"),
    ("keepaway_3v2", {"time_limit": 0}, "time_limit"),
    ("keepaway_3v2", {"time_limit": float("nan")}, "time_limit"),
])
def test_load_rejects_bad_names_and_values(name, overrides, word):
  with pytest.raises(ValueError, match=word):
    tasks.load(name, **overrides)


def test_load_accepts_every_override():
  env = tasks.load("keepaway_3v2", keepers=4, takers=3, region=25, vision="limited",
                   noise=False, seed=np.int64(3), time_limit=math.inf)
  assert env.task.config == dict(keepers=4, takers=3, region=25.0, vision="limited",
                                 noise=False, seed=3, time_limit=math.inf)


def snapshot(env):
  d = env.physics.data
  return (d.qpos.copy(), d.qvel.copy(), d.qfrc_applied.copy(), env.task.cycle,
          env.task.referee.taken_counter, env.task.random.bit_generator.state)


BAD_ACTIONS = [
    (np.zeros((4, 5)), "shape"),
    (np.zeros((5, 4)), "shape"),
    (np.zeros(25), "shape"),
    ([[0.0] * 5] * 4 + [[0.0] * 4], "numeric"),
    (np.where(np.eye(5, dtype=bool), np.nan, 0.0), "finite"),
    (np.full((5, 5), np.inf), "finite"),
    (np.full((5, 5), 1.5), r"in \[-1, 1\]"),
    ([["a"] * 5] * 5, "numeric"),
]


@pytest.mark.parametrize("action,word", BAD_ACTIONS)
def test_bad_actions_raise_and_change_nothing(action, word):
  env = tasks.load(seed=1)
  env.reset()
  env.step(idle(env))
  before = snapshot(env)
  with pytest.raises(ValueError, match=word):
    env.step(action)
  after = snapshot(env)
  for a, b in zip(before[:3], after[:3]):
    np.testing.assert_array_equal(a, b)
  assert before[3:] == after[3:]
  assert env.step(idle(env)).mid()          # still usable


def test_the_error_names_the_player_and_field():
  env = tasks.load(seed=1)
  env.reset()
  action = idle(env)
  action[3, 2] = np.nan
  with pytest.raises(ValueError, match=r"action\[3\] \(taker_0\) kick_x must be finite"):
    env.step(action)


def test_a_bad_action_on_a_fresh_environment_is_also_rejected():
  env = tasks.load(seed=1)
  with pytest.raises(ValueError, match="shape"):
    env.step(np.zeros(3))
  assert env.step(idle(env)).first()


def test_a_list_of_player_rows_is_accepted():
  env = tasks.load(seed=1)
  env.reset()
  assert env.step([np.zeros(5) for _ in range(5)]).mid()
