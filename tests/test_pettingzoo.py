"""The PettingZoo adapter (the optional `pettingzoo` extra, installed by the test command)."""

import math

import numpy as np
import pytest

pettingzoo = pytest.importorskip("pettingzoo")

from keepaway_mj.adapters.pettingzoo_env import KeepawayParallelEnv  # noqa: E402

AGENTS = ["keeper_0", "keeper_1", "keeper_2", "taker_0", "taker_1"]


def nothing(command=0, power=0.0, direction=0.0, neck=0.0):
  return {"command": command, "power": power, "direction": direction, "neck": neck}


def test_pettingzoo_api_and_seed_tests():
  from pettingzoo.test import parallel_api_test, parallel_seed_test
  parallel_api_test(KeepawayParallelEnv(), num_cycles=400)
  parallel_seed_test(lambda: KeepawayParallelEnv(vision="limited"), num_cycles=200)


def test_each_agent_acts_with_its_own_command_dict():
  env = KeepawayParallelEnv(noise=False)
  obs, _ = env.reset(seed=0)
  space = env.action_space("keeper_0")
  assert set(space) == {"command", "power", "direction", "neck"}
  assert space["command"].n == 4 and space["power"].shape == ()
  assert space.contains(space.sample())
  before = env._env.physics.headings().copy()
  # keeper_1 turns a quarter circle at rest; taker_0 turns its neck 45°.
  actions = {a: nothing() for a in AGENTS}
  actions["keeper_1"] = nothing(command=2, direction=0.5)
  actions["taker_0"] = nothing(neck=0.25)
  obs, *_ = env.step(actions)
  heading, neck = env._env.physics.headings(), env._env.physics.necks()
  assert math.remainder(heading[1] - before[1] - math.pi / 2, 2 * math.pi) == pytest.approx(0.0)
  assert neck[3] == pytest.approx(math.pi / 4)
  # Its own heading and neck end the observation, after position and velocity.
  for i, agent in enumerate(AGENTS):
    np.testing.assert_allclose(obs[agent][-2:], [heading[i], neck[i]])
    assert env.observation_space(agent).contains(obs[agent])
  assert env.render_mode is None


def test_pettingzoo_agents_and_episode_end():
  env = KeepawayParallelEnv(time_limit=0.5)
  obs, infos = env.reset(seed=0)
  assert list(obs) == AGENTS
  assert all(env.observation_space(a).contains(o) for a, o in obs.items())
  for _ in range(5):
    obs, rewards, terms, truncs, infos = env.step({a: nothing() for a in env.agents})
  assert all(truncs.values()) and not any(terms.values()) and env.agents == []
  with pytest.raises(RuntimeError, match="reset"):
    env.step({})


def test_the_same_seed_repeats_an_episode_after_others_were_played():
  env = KeepawayParallelEnv()
  rng = np.random.default_rng(0)

  def episode(seed):
    obs, _ = env.reset(seed=seed)
    trace = [obs["keeper_0"]]
    for _ in range(30):
      obs, *_ = env.step({a: nothing(int(rng.integers(4)), *rng.uniform(-1, 1, 3))
                          for a in env.agents})
      if not env.agents:
        break
      trace.append(obs["keeper_0"])
    return np.array(trace)

  rng = np.random.default_rng(0)
  first = episode(3)
  episode(4)
  rng = np.random.default_rng(0)
  np.testing.assert_array_equal(episode(3), first)


@pytest.mark.parametrize("bad,word", [
    ({"command": 1, "power": 0.0, "direction": 0.0}, "keys"),
    ({**nothing(), "dash": 0.0}, "keys"),
    (nothing(command=4), "command"),
    (nothing(command=1.0), "command"),
    (nothing(command=True), "command"),
    (nothing(power=1.5), "power"),
    (nothing(direction=float("nan")), "direction"),
    (nothing(neck=np.zeros(2)), "neck"),
    (nothing(power=0.5 + 0j), "power"),
    (nothing(direction="0.5"), "direction"),
    (nothing(neck=True), "neck"),
    (nothing(command=np.complex128(1)), "command"),
    (nothing(command="1"), "command"),
    (nothing(command=np.ma.masked_array(1, mask=True)), "command"),
    (nothing(power=np.ma.masked_array(0.5, mask=True)), "power"),
    (nothing(neck=np.ma.masked), "neck"),
    (np.zeros(4), "dict"),
    (None, "dict"),
])
def test_a_bad_action_names_the_agent_and_changes_nothing(bad, word):
  env = KeepawayParallelEnv()
  env.reset(seed=0)
  state = env._env.physics.data.qpos.copy(), env._env.task.cycle
  actions = {a: nothing() for a in AGENTS}
  actions["taker_1"] = bad
  with pytest.raises(ValueError, match=f"taker_1.*{word}"):
    env.step(actions)
  np.testing.assert_array_equal(env._env.physics.data.qpos, state[0])
  assert env._env.task.cycle == state[1]
  env.step({a: nothing() for a in AGENTS})      # still usable


def test_missing_agents_and_no_actions_are_errors():
  env = KeepawayParallelEnv()
  env.reset(seed=0)
  with pytest.raises(ValueError, match="no action"):
    env.step({"keeper_0": nothing()})
  with pytest.raises(ValueError, match="unknown"):
    env.step({**{a: nothing() for a in AGENTS}, "referee": nothing()})
  with pytest.raises(ValueError):
    env.step(None)


def test_render_mode_and_numpy_sizes():
  env = KeepawayParallelEnv(keepers=np.int64(3), takers=np.int32(2), region=np.float64(20.0),
                            render_mode="rgb_array")
  assert env.render_mode == "rgb_array" and "rgb_array" in env.metadata["render_modes"]
  obs, _ = env.reset(seed=np.int64(0))
  np.testing.assert_array_equal(obs["keeper_0"], KeepawayParallelEnv().reset(seed=0)[0]["keeper_0"])
  with pytest.raises(RuntimeError, match="MUJOCO_GL=egl"):    # the tests have no OpenGL
    env.render()
  with pytest.raises(ValueError, match="render_mode"):
    KeepawayParallelEnv(render_mode="human")
  with pytest.raises(ValueError, match="keepers"):
    KeepawayParallelEnv(keepers=200)
