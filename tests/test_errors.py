"""Bad input raises ValueError naming the problem, before any physics runs."""

import collections
import math
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest
from dm_env import specs

from conftest import idle
from keepaway_mj import tasks


@pytest.mark.parametrize("name,overrides,word", [
    ("keepaway_9v9", {}, "keepaway_9v9"),
    ("keepaway_3v2", {"keeper": 3}, "keeper"),
    ("keepaway_3v2", {"keepers": 1}, "keepers"),
    ("keepaway_3v2", {"keepers": 12}, "keepers"),
    ("keepaway_3v2", {"keepers": 3.0}, "keepers"),
    ("keepaway_3v2", {"takers": 0}, "takers"),
    ("keepaway_3v2", {"takers": 12}, "takers"),
    ("keepaway_3v2", {"region": -3}, "region"),
    ("keepaway_3v2", {"region": float("nan")}, "region"),
    ("keepaway_3v2", {"region": "20"}, "region"),
    ("keepaway_3v2", {"region": b"20"}, "region"),
    ("keepaway_3v2", {"keepers": "3"}, "keepers"),
    ("keepaway_3v2", {"vision": "x-ray"}, "vision"),
    ("keepaway_3v2", {"vision": ["full"]}, "vision"),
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
                                 noise=False, seed=3, time_limit=None)
  env = tasks.load(time_limit=30)
  assert env.task.config["time_limit"] == 30.0


def test_load_accepts_numpy_integers_and_up_to_eleven_a_side():
  env = tasks.load(keepers=np.int32(11), takers=np.int64(11), region=np.int64(40),
                   seed=np.uint8(7))
  assert env.task.config["keepers"] == 11 and env.task.config["takers"] == 11
  assert env.task.config["region"] == 40.0 and env.task.config["seed"] == 7
  assert type(env.task.config["seed"]) is int and type(env.task.config["keepers"]) is int
  step = env.reset()
  assert step.observation["position"].shape == (22, 23, 2)
  assert env.step(tasks.no_op(22)).mid()


def test_action_spec_is_the_contract():
  env = tasks.load(keepers=4, takers=3, region=25.0, seed=0)
  spec = env.action_spec()
  assert isinstance(spec, collections.OrderedDict)
  assert list(spec) == ["command", "power", "direction", "neck"]
  for key, s in spec.items():
    assert isinstance(s, specs.BoundedArray) and s.shape == (7,) and s.name == key
  assert spec["command"].dtype == np.int64
  np.testing.assert_array_equal(spec["command"].minimum, 0)
  np.testing.assert_array_equal(spec["command"].maximum, 3)
  for key in ("power", "direction", "neck"):
    assert spec[key].dtype == np.float64
    np.testing.assert_array_equal(spec[key].minimum, -1.0)
    np.testing.assert_array_equal(spec[key].maximum, 1.0)
  # The spec's own values, and the no-op, are valid actions.
  action = {k: s.generate_value() for k, s in spec.items()}
  env.reset()
  assert env.step(action).mid()
  for key, value in tasks.no_op(7).items():
    spec[key].validate(value)


def snapshot(env):
  return (env.physics.get_state().copy(), env.physics.data.qfrc_applied.copy(), env.task.cycle,
          env.task.referee.taken_counter, env.task.random.bit_generator.state,
          env.physics.necks().copy())


def with_(key, value):
  """The 3v2 no-op action with one field replaced (value None: the key removed)."""
  action = tasks.no_op(5)
  if value is None:
    del action[key]
  else:
    action[key] = value
  return action


def one(key, i, value, dtype=float):
  a = tasks.no_op(5)[key].astype(dtype)
  a[i] = value
  return with_(key, a)


BAD_ACTIONS = [
    (np.zeros((5, 5)), "dict"),
    ([0, 0, 0, 0], "dict"),
    ("dash", "dict"),
    ({**tasks.no_op(5), "kick": np.zeros(5)}, r"unknown \['kick'\]"),
    (with_("neck", None), r"missing \['neck'\]"),
    (with_("command", None), r"missing \['command'\]"),
    ({"a": 1, "b": 2, "c": 3, "d": 4}, "missing"),
    (with_("power", np.zeros(4)), r"action\['power'\] must have shape \(5,\)"),
    (with_("power", np.zeros((5, 1))), r"action\['power'\] must have shape"),
    (with_("command", np.zeros(6, np.int64)), r"action\['command'\] must have shape"),
    (with_("neck", 0.0), r"action\['neck'\] must have shape"),
    (with_("direction", [[0.0], [0.0, 1.0]]), r"action\['direction'\]"),
    (one("power", 2, np.nan), r"action\['power'\]\[2\] \(keeper_2\) must be finite"),
    (one("direction", 3, np.inf), r"action\['direction'\]\[3\] \(taker_0\) must be finite"),
    (one("neck", 4, -np.inf), r"action\['neck'\]\[4\] \(taker_1\) must be finite"),
    (one("power", 0, 1.5), r"action\['power'\]\[0\] \(keeper_0\) must be in \[-1, 1\]"),
    (one("neck", 1, -1.0001), r"action\['neck'\]\[1\] \(keeper_1\) must be in \[-1, 1\]"),
    (one("direction", 4, 2, np.int64), r"action\['direction'\]\[4\] \(taker_1\)"),
    (one("command", 3, 4, np.int64), r"action\['command'\]\[3\] \(taker_0\) must be 0"),
    (one("command", 0, -1, np.int64), r"action\['command'\]\[0\] \(keeper_0\) must be 0"),
    (one("command", 1, 9, np.uint8), r"action\['command'\]\[1\] \(keeper_1\)"),
    (with_("command", np.zeros(5)), r"action\['command'\] must hold integers"),
    (with_("command", np.ones(5, bool)), r"action\['command'\] must hold integers"),
    (with_("command", np.zeros(5, complex)), r"action\['command'\] must hold integers"),
    (with_("command", np.array(["1"] * 5)), r"action\['command'\] must hold integers"),
    (with_("command", [1.0, 0, 0, 0, 0]), r"action\['command'\] must hold integers"),
    (with_("command", [1, None, 0, 0, 0]), r"action\['command'\]"),
    (with_("power", np.ones(5, bool)), r"action\['power'\] must hold real numbers"),
    (with_("power", np.zeros(5, complex)), r"action\['power'\] must hold real numbers"),
    (with_("power", np.array(["0.5"] * 5)), r"action\['power'\] must hold real numbers"),
    (with_("direction", ["a"] * 5), r"action\['direction'\] must hold real numbers"),
    (with_("power", np.ma.masked_array(np.zeros(5), mask=[0, 1, 0, 0, 0])),
     r"action\['power'\] is a masked array"),
    (with_("command", np.ma.masked_array(np.zeros(5, np.int64))),
     r"action\['command'\] is a masked array"),
    # The value as given, not as it wraps in int64 (-9223372036854775808).
    (one("command", 2, 2**63, np.uint64), r"action\['command'\]\[2\] \(keeper_2\) must be .*, "
     r"got 9223372036854775808$"),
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
  for a, b in zip(before[:2], after[:2]):
    np.testing.assert_array_equal(a, b)
  assert before[2:5] == after[2:5]
  np.testing.assert_array_equal(before[5], after[5])
  assert env.step(idle(env)).mid()          # still usable


def test_a_bad_command_after_a_valid_one_changes_nothing():
  # Player 0 would dash, player 4's command is bad: player 0 must not have moved either.
  env = tasks.load(seed=1, noise=False)
  env.reset()
  action = idle(env)
  action["command"][0] = 1
  action["power"][0] = 1.0
  action["neck"][0] = 0.5
  action["power"][4] = np.nan
  before = snapshot(env)
  with pytest.raises(ValueError, match=r"\(taker_1\)"):
    env.step(action)
  np.testing.assert_array_equal(before[0], snapshot(env)[0])


def test_integer_and_float32_values_are_accepted():
  env = tasks.load(seed=1)
  env.reset()
  action = {"command": np.array([1, 2, 3, 0, 1], np.int32),
            "power": np.array([1, -1, 0, 0, 1], np.int64),
            "direction": np.full(5, 0.5, np.float32), "neck": [0.0, 0.1, -0.1, 1.0, -1.0]}
  assert env.step(action).mid()


def odd_layouts(action):
  """`action` as read-only, strided, and 32-bit arrays: valid, but not the kernels' types."""
  read_only = {k: v.copy() for k, v in action.items()}
  for v in read_only.values():
    v.setflags(write=False)
  strided = {k: np.repeat(v, 2)[::2] for k, v in action.items()}
  narrow = {k: v.astype(np.int32 if k == "command" else np.float32) for k, v in action.items()}
  unaligned = {}
  for k, v in action.items():      # the same values at an odd byte offset
    buffer = np.zeros(v.nbytes + 1, np.uint8)
    unaligned[k] = np.frombuffer(buffer[1:].data, v.dtype)
    unaligned[k][:] = v
  big_endian = {k: v.astype(v.dtype.newbyteorder(">")) for k, v in action.items()}
  return {"read-only": read_only, "strided": strided, "32-bit": narrow, "unaligned": unaligned,
          "big-endian": big_endian}


def test_valid_actions_of_other_layouts_compile_nothing_and_play_the_same():
  from keepaway_mj.tasks import keepaway, physics
  kernels = [keepaway._all_valid, keepaway._first_bad, physics._apply_commands]
  # Values that float32 holds exactly, so every layout is the same action.
  action = {"command": np.array([1, 2, 3, 0, 1]), "power": np.array([1.0, -0.5, 0.25, 0.0, 0.75]),
            "direction": np.array([0.5, -0.25, 0.125, 0.0, -1.0]),
            "neck": np.array([0.0, 0.5, -0.5, 0.25, -0.125])}

  def played(a):
    env = tasks.load(seed=3)
    env.reset()
    env.step(idle(env))
    signatures = [len(k.signatures) for k in kernels]
    step = env.step(a)
    assert [len(k.signatures) for k in kernels] == signatures      # nothing compiled
    return env.physics.get_state().copy(), step.observation["position"].copy()

  state, seen = played(action)
  for name, odd in odd_layouts(action).items():
    odd_state, odd_seen = played(odd)
    np.testing.assert_array_equal(odd_state, state, err_msg=name)
    np.testing.assert_array_equal(odd_seen, seen, err_msg=name)


def test_a_bad_action_on_a_fresh_environment_is_also_rejected():
  env = tasks.load(seed=1)
  with pytest.raises(ValueError, match="dict"):
    env.step(np.zeros(3))
  with pytest.raises(ValueError, match=r"action\['command'\]\[0\]"):
    env.step(one("command", 0, 7, np.int64))
  assert env.step(idle(env)).first()


def test_a_bad_action_on_the_resetting_step_is_rejected():
  env = tasks.load(seed=1, time_limit=0.1)
  env.reset()
  assert env.step(idle(env)).last()
  with pytest.raises(ValueError, match="missing"):
    env.step(with_("power", None))
  assert env.step(idle(env)).first()


@pytest.mark.parametrize("script,flags,word", [
    ("examples/gym_random.py", ["--hours", "-1"], "--hours"),
    ("examples/gym_q_learning.py", ["--alpha", "nan"], "--alpha"),
    ("examples/gym_q_learning.py", ["--seed", "-2"], "--seed"),
    ("benchmarks/bench_env.py", ["--repeats", "0"], "--repeats"),
    ("benchmarks/bench_team.py", ["--cycles", "-5"], "--cycles"),
    ("benchmarks/bench_learning.py", ["--repeats", "0"], "--repeats"),
    ("benchmarks/bench_learning.py", ["--hours", "-1"], "hours"),
])
def test_scripts_refuse_nonsense_flags(script, flags, word):
  root = pathlib.Path(__file__).resolve().parent.parent
  run = subprocess.run([sys.executable, str(root / script), *flags], capture_output=True,
                       text=True, timeout=300, env={**os.environ, "PYTHONPATH": str(root)})
  assert run.returncode == 2 and word in run.stderr and "Traceback" not in run.stderr, run.stderr
