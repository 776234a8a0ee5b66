"""The keepers as PettingZoo agents at their decision steps (the optional `pettingzoo` extra)."""

import copy
import importlib.util
import pathlib

import numpy as np
import pytest

pettingzoo = pytest.importorskip("pettingzoo")

from keepaway_mj import params  # noqa: E402
from keepaway_mj.adapters.gym_env import KeepawayEnv  # noqa: E402
from keepaway_mj.adapters.keepers_env import KeepersParallelEnv, aec_env  # noqa: E402
from keepaway_mj.experiments import learning  # noqa: E402
from keepaway_mj.records import curve  # noqa: E402

KEEPERS = ["keeper_0", "keeper_1", "keeper_2"]
ROOT = pathlib.Path(__file__).resolve().parent.parent


def test_pettingzoo_api_and_seed_tests_both_ways():
  from pettingzoo.test import api_test, parallel_api_test, parallel_seed_test, seed_test
  parallel_api_test(KeepersParallelEnv(), num_cycles=300)
  parallel_seed_test(lambda: KeepersParallelEnv(vision="quantised"), num_cycles=200)
  api_test(aec_env(), num_cycles=300)
  seed_test(lambda: aec_env(vision="limited"), num_cycles=200)


def play(env, seed, choose):
  """One episode; returns the steps' (observations, rewards, infos) and the end."""
  observations, infos = env.reset(seed=seed)
  steps = []
  while env.agents:
    actions = {a: choose(a, infos[a]) for a in env.agents}
    observations, rewards, terminations, truncations, infos = env.step(actions)
    steps.append((observations, rewards, infos, terminations, truncations))
  return steps


def test_a_keepers_rewards_add_up_to_the_time_between_its_decisions_and_to_the_end():
  env = KeepersParallelEnv()
  observations, infos = env.reset(seed=4)
  decided = {a: None for a in KEEPERS}           # the cycle of each keeper's last decision
  owed = {a: 0.0 for a in KEEPERS}
  between = []
  rng = np.random.default_rng(0)
  while env.agents:
    for a in KEEPERS:
      if infos[a]["deciding"]:
        if decided[a] is not None:
          between.append((owed[a], (infos[a]["cycles"] - decided[a]) * params.TIMING.cycle_s))
        decided[a], owed[a] = infos[a]["cycles"], 0.0
    actions = {a: int(rng.integers(3)) for a in env.agents}
    observations, rewards, terminations, truncations, infos = env.step(actions)
    for a in KEEPERS:
      assert rewards[a] == 0.0 or decided[a] is not None     # nothing before its first
      owed[a] += rewards[a]
  assert between, "no keeper decided twice"
  for got, want in between:
    assert got == pytest.approx(want)
  end = infos["keeper_0"]["cycles"]
  for a in KEEPERS:
    if decided[a] is not None:
      assert owed[a] == pytest.approx((end - decided[a]) * params.TIMING.cycle_s)
  # All end together, and the episode's end is each one's.
  assert all(terminations.values()) and not any(truncations.values()) and env.agents == []
  assert {infos[a]["end_reason"] for a in KEEPERS} <= {"taken", "out"}


def test_only_the_deciding_keepers_actions_are_carried_out():
  hold = play(KeepersParallelEnv(), 5, lambda a, info: 0)
  noisy = play(KeepersParallelEnv(), 5, lambda a, info: 0 if info["deciding"] else 2)
  assert len(hold) == len(noisy)
  for (o1, r1, i1, *_), (o2, r2, i2, *_) in zip(hold, noisy):
    assert r1 == r2 and i1 == i2
    assert all(np.array_equal(o1[a], o2[a]) for a in KEEPERS)


def test_the_deciding_keeper_sees_what_the_gymnasium_env_shows_it():
  # The same seed and the same decisions: the same game at every decision.
  rng = np.random.default_rng(1)
  choices = [int(rng.integers(3)) for _ in range(500)]
  gym = KeepawayEnv()
  obs, info = gym.reset(seed=6)
  env = KeepersParallelEnv()
  observations, infos = env.reset(seed=6)
  k = 0
  while env.agents:
    deciding = [a for a in KEEPERS if infos[a]["deciding"]]
    actions = {a: 0 for a in KEEPERS}
    for a in deciding:
      assert f"keeper_{info['forward']}" == a and info["cycles"] == infos[a]["cycles"]
      np.testing.assert_array_equal(obs, observations[a])
      actions[a] = choices[k]
      obs, reward, terminated, truncated, info = gym.step(choices[k])
      k += 1
    observations, rewards, terminations, truncations, infos = env.step(actions)
  assert terminated and info["cycles"] == infos["keeper_0"]["cycles"]
  assert info["end_reason"] == infos["keeper_0"]["end_reason"]


def test_bad_actions_are_refused_and_change_nothing():
  env = KeepersParallelEnv()
  observations, infos = env.reset(seed=2)
  cycle = env._game.cycle
  for actions, match in (([0, 0, 0], "dict"), ({"keeper_0": 0}, "no action for"),
                         ({**dict.fromkeys(KEEPERS, 0), "taker_0": 0}, "unknown"),
                         ({**dict.fromkeys(KEEPERS, 0), "keeper_1": 3}, "keeper_1"),
                         ({**dict.fromkeys(KEEPERS, 0), "keeper_2": True}, "keeper_2"),
                         ({**dict.fromkeys(KEEPERS, 0), "keeper_0": 1.0}, "keeper_0")):
    with pytest.raises(ValueError, match=match):
      env.step(actions)
    assert env._game.cycle == cycle and env.agents == KEEPERS
  with pytest.raises(ValueError, match="seed"):
    env.reset(seed=-1)
  with pytest.raises(ValueError, match="render_mode"):
    KeepersParallelEnv(render_mode="human")


def test_a_copy_between_episodes_plays_on_alike_and_one_during_an_episode_is_refused():
  env = KeepersParallelEnv(vision="quantised")
  play(env, 8, lambda a, info: 1)
  twin = copy.deepcopy(env)
  first, second = (play(e, None, lambda a, info: 1) for e in (env, twin))
  assert [s[2] for s in first] == [s[2] for s in second]
  env.reset()
  with pytest.raises(TypeError, match="between episodes"):
    copy.deepcopy(env)


def test_supersuits_vector_wrappers_take_it():
  ss = pytest.importorskip("supersuit")
  vec = ss.concat_vec_envs_v1(ss.pettingzoo_env_to_vec_env_v1(KeepersParallelEnv()), 2,
                              num_cpus=0, base_class="gymnasium")
  obs, _ = vec.reset(seed=0)
  assert obs.shape == (6, 13)
  played = 0.0
  for _ in range(200):
    obs, rewards, *_ = vec.step(np.zeros(6, np.int64))
    played += rewards.sum()
  assert played > 0 and np.isfinite(obs).all()
  for vision in ("full", "limited", "quantised"):
    norm = ss.normalize_obs_v0(KeepersParallelEnv(vision=vision))   # finite bounds: it scales them
    steps, seed = 0, 0
    while steps < 5:            # whole episodes, every observation, the clipped ones too
      obs, _ = norm.reset(seed=seed)
      while norm.agents:
        assert all(0.0 <= o.min() and o.max() <= 1.0 for o in obs.values()), vision
        obs, *_ = norm.step(dict.fromkeys(norm.agents, 1))
        steps += 1
      assert all(0.0 <= o.min() and o.max() <= 1.0 for o in obs.values()), vision
      seed += 1


def test_the_example_learns_the_very_run_of_learn_with_the_same_seed(tmp_path):
  spec = importlib.util.spec_from_file_location("keepers_q", ROOT / "examples" /
                                                "keepers_q_learning.py")
  example = importlib.util.module_from_spec(spec)
  spec.loader.exec_module(example)
  rows = example.train(0.3, 3, "full")
  learning.run(learning.LearnConfig(seed=3, hours=0.3), tmp_path)
  assert curve.read(tmp_path / "curve.csv") == curve.parse(curve.text(rows))


def test_reset_reports_the_episodes_that_ended_before_any_decision():
  # Five cycles are not always enough for a keeper to reach the ball: those episodes are
  # played through by reset and listed, so a caller can count all simulated time.
  env = KeepersParallelEnv(time_limit=0.5)
  skipped, played = [], 0
  observations, infos = env.reset(seed=3)
  for _ in range(20):
    skipped += infos["keeper_0"]["skipped"]
    while env.agents:
      observations, rewards, terminations, truncations, infos = env.step(dict.fromkeys(KEEPERS, 0))
    assert all(truncations.values())
    played += infos["keeper_0"]["cycles"]
    observations, infos = env.reset()
  skipped += infos["keeper_0"]["skipped"]
  assert skipped and {reason for _, reason in skipped} == {"time"}
  total = env._game.runner.total_cycles - env._game.cycle      # less the episode under way
  assert played + sum(cycles for cycles, _ in skipped) == total
