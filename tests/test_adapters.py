"""The gymnasium adapter."""

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import keepaway_mj  # noqa: F401
from keepaway_mj.adapters.gym_env import KeepawayEnv
from keepaway_mj.decisions.state_variables import state_variables


def test_check_env_passes():
  check_env(gymnasium.make("keepaway_mj/Keepaway-v0").unwrapped)
  check_env(gymnasium.make("keepaway_mj/Keepaway-v0", vision="limited", keepers=4, takers=3,
                           region=25.0).unwrapped)


def test_make_with_and_without_the_import():
  env = gymnasium.make("keepaway_mj/Keepaway-v0", keepers=4, takers=3, region=25.0)
  assert env.observation_space.shape == (19,) and env.action_space.n == 4
  env = gymnasium.make("keepaway_mj:keepaway_mj/Keepaway-v0", vision="limited")
  obs, info = env.reset(seed=0)
  assert env.observation_space.contains(obs) and set(info) == {"forward", "cycles", "end_reason"}
  with pytest.raises(ValueError, match="keepers"):
    gymnasium.make("keepaway_mj/Keepaway-v0", keepers=1)


def test_observations_are_the_coachs_state_variables():
  env = KeepawayEnv()                        # full vision: beliefs are the true state
  obs, info = env.reset(seed=2)
  for _ in range(60):
    truth, _ = state_variables(env.runner.env.physics.positions(), info["forward"] + 1, 3)
    np.testing.assert_allclose(obs, np.clip(truth, 0, env.observation_space.high), atol=1e-12)
    obs, _, terminated, truncated, info = env.step(int(np.argmax(obs[11:13])) % 3)
    if terminated or truncated:
      obs, info = env.reset()


def play(env, seed, actions_seed=0):
  rng = np.random.default_rng(actions_seed)
  obs, info = env.reset(seed=seed)
  first, rewards, trace = info["cycles"], [], [obs]
  while True:
    obs, reward, terminated, truncated, info = env.step(int(rng.integers(3)))
    rewards.append(reward)
    trace.append(obs)
    if terminated or truncated:
      return first, rewards, info, np.array(trace)


def test_rewards_add_up_to_the_duration_after_the_first_decision():
  env = KeepawayEnv()
  for seed in range(5):
    first, rewards, info, _ = play(env, seed)
    assert sum(rewards) == pytest.approx((info["cycles"] - first) / 10)
    assert all(r >= 0 for r in rewards)
    assert info["end_reason"] in ("taken", "out")


def test_time_limit_truncates():
  env = KeepawayEnv(time_limit=0.8)
  _, _, info, _ = play(env, 0)
  assert info["end_reason"] == "time" and info["cycles"] == 8


def test_the_same_seed_gives_the_same_episode():
  a = play(KeepawayEnv(), 11)
  b = play(KeepawayEnv(), 11)
  np.testing.assert_array_equal(a[3], b[3])
  assert a[1] == b[1]
  c = play(KeepawayEnv(), 12)
  assert len(c[3]) != len(a[3]) or not np.array_equal(c[3], a[3])


def test_reseeding_repeats_an_episode_although_headings_carry_over():
  env = KeepawayEnv()
  a = play(env, 11)
  play(env, 12)                       # the coach keeps this episode's headings for the next
  np.testing.assert_array_equal(play(env, 11)[3], a[3])


@pytest.mark.parametrize("action,word", [(3, r"\[0, 2\]"), (-1, r"\[0, 2\]"), (1.0, "integer"),
                                         ("1", "integer"), (True, "integer")])
def test_bad_actions_are_clear_errors(action, word):
  env = KeepawayEnv()
  env.reset(seed=0)
  with pytest.raises(ValueError, match=word):
    env.step(action)
  env.step(0)                                 # still usable


def test_render_is_refused_clearly():
  with pytest.raises(ValueError, match="render"):
    KeepawayEnv(render_mode="human")
