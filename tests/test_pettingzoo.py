"""The PettingZoo adapter (the optional `pettingzoo` extra, installed by the test command)."""

import numpy as np
import pytest

pettingzoo = pytest.importorskip("pettingzoo")


def test_pettingzoo_api_and_seed_tests():
  from pettingzoo.test import parallel_api_test, parallel_seed_test
  from keepaway_mj.adapters.pettingzoo_env import KeepawayParallelEnv
  parallel_api_test(KeepawayParallelEnv(), num_cycles=400)
  parallel_seed_test(lambda: KeepawayParallelEnv(vision="limited"), num_cycles=200)


def test_pettingzoo_agents_and_episode_end():
  from keepaway_mj.adapters.pettingzoo_env import KeepawayParallelEnv
  env = KeepawayParallelEnv(time_limit=0.5)
  obs, infos = env.reset(seed=0)
  assert list(obs) == ["keeper_0", "keeper_1", "keeper_2", "taker_0", "taker_1"]
  assert all(env.observation_space(a).contains(o) for a, o in obs.items())
  for cycle in range(5):
    obs, rewards, terms, truncs, infos = env.step({a: np.zeros(5) for a in env.agents})
  assert all(truncs.values()) and not any(terms.values()) and env.agents == []
  with pytest.raises(RuntimeError, match="reset"):
    env.step({})
  env.reset(seed=0)
  with pytest.raises(ValueError, match="no action"):
    env.step({"keeper_0": np.zeros(5)})
