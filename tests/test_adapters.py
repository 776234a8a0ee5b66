"""The gymnasium adapter."""

import signal

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import keepaway_mj  # noqa: F401
from keepaway_mj.adapters.decision_game import MAX_EMPTY_EPISODES
from keepaway_mj.adapters.gym_env import KeepawayEnv
from keepaway_mj.decisions.state_variables import names, state_variables


@pytest.mark.parametrize("size", [dict(), dict(keepers=2, takers=1, region=8.0),
                                  dict(vision="limited", keepers=4, takers=3, region=25.0),
                                  dict(keepers=5, takers=4, region=30.0, vision="quantised"),
                                  dict(keepers=11, takers=11, region=8.0)])
def test_check_env_passes(size):
  # The render check needs OpenGL: tests/test_interfaces.py runs it where EGL works.
  check_env(gymnasium.make("keepaway_mj/Keepaway-v6", **size).unwrapped, skip_render_check=True)


def test_make_with_and_without_the_import():
  env = gymnasium.make("keepaway_mj/Keepaway-v6", keepers=4, takers=3, region=25.0)
  assert env.observation_space.shape == (19,) and env.action_space.n == 4
  env = gymnasium.make("keepaway_mj:keepaway_mj/Keepaway-v6", vision="limited")
  obs, info = env.reset(seed=0)
  assert env.observation_space.contains(obs) and set(info) == {"forward", "cycles", "end_reason"}
  with pytest.raises(ValueError, match="keepers"):
    gymnasium.make("keepaway_mj/Keepaway-v6", keepers=1)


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
                                         ("1", "integer"), (True, "integer"),
                                         (np.True_, "integer"), (1 + 0j, "integer"),
                                         (np.complex128(1), "integer"), (np.array(1.0), "integer"),
                                         (np.array([1]), "integer"), (None, "integer"),
                                         (np.ma.masked_array(1, mask=True), "integer")])
def test_bad_actions_are_clear_errors(action, word):
  env = KeepawayEnv()
  env.reset(seed=0)
  with pytest.raises(ValueError, match=word):
    env.step(action)
  env.step(0)                                 # still usable


def test_render_is_refused_clearly():
  with pytest.raises(ValueError, match="render_mode"):
    KeepawayEnv(render_mode="human")


def test_rgb_array_without_a_renderer_is_a_clear_error():
  # The tests run with MUJOCO_GL=disable: making the env (as SB3's make_vec_env does)
  # must work, and only render() may fail, saying what to set.
  env = gymnasium.make("keepaway_mj/Keepaway-v6", render_mode="rgb_array")
  assert env.render_mode == "rgb_array"
  env.reset(seed=0)
  with pytest.raises(RuntimeError, match="MUJOCO_GL=egl.*MUJOCO_GL=osmesa"):
    env.render()
  env.step(0)                                 # still usable
  assert KeepawayEnv().render() is None       # no render_mode: gymnasium's warning, no frame


@pytest.mark.parametrize("mode", ["sync", "async"])
def test_vector_envs_run_through_episode_ends(mode):
  envs = gymnasium.make_vec("keepaway_mj/Keepaway-v6", num_envs=2, vectorization_mode=mode,
                            time_limit=3.0)
  envs.action_space.seed(0)
  obs, info = envs.reset(seed=0)
  ends, reasons = 0, set()
  try:
    while ends < 6:
      obs, reward, terminated, truncated, info = envs.step(envs.action_space.sample())
      assert envs.observation_space.contains(obs)
      assert info["forward"].dtype.kind == "i" and info["cycles"].dtype.kind == "i"
      assert all(isinstance(r, str) for r in info["end_reason"])
      done = terminated | truncated
      ends += int(done.sum())
      reasons |= set(info["end_reason"][done])
      assert set(info["end_reason"][~done]) <= {""}
  finally:
    envs.close()
  assert reasons <= {"taken", "out", "time"} and reasons


def test_every_info_key_keeps_its_type():
  env = KeepawayEnv(time_limit=2.0)
  types = None
  for seed in range(4):
    _, info = env.reset(seed=seed)
    while True:
      seen = {k: type(v) for k, v in info.items()}
      assert seen == (types or seen)
      types = seen
      *_, terminated, truncated, info = env.step(0)
      if terminated or truncated:
        assert {k: type(v) for k, v in info.items()} == types
        break
  assert types == {"forward": int, "cycles": int, "end_reason": str}


def test_reset_gives_up_when_no_episode_reaches_a_decision():
  # A 1-cycle time limit ends every episode before any forward reaches the ball: reset
  # used to loop forever.  The alarm turns a hang into a failure.
  def hung(*_):
    raise TimeoutError("reset() hung")
  previous = signal.signal(signal.SIGALRM, hung)
  signal.alarm(60)
  try:
    with pytest.raises(ValueError, match=f"{MAX_EMPTY_EPISODES} episodes.*time_limit=0.1"):
      KeepawayEnv(time_limit=0.1).reset(seed=0)
  finally:
    signal.alarm(0)
    signal.signal(signal.SIGALRM, previous)


@pytest.mark.parametrize("size", [dict(), dict(keepers=2, takers=1, region=8.0)])
def test_the_final_observation_is_a_fresh_view_of_the_end(size):
  env = KeepawayEnv(**size)                   # full vision: beliefs are the true state
  keepers = env.keepers
  for seed in range(3):
    obs, info = env.reset(seed=seed)
    while True:
      previous = obs
      obs, _, terminated, truncated, info = env.step(0)
      if terminated or truncated:
        break
    assert obs is not previous and not np.shares_memory(obs, previous)
    assert env.observation_space.contains(obs)
    truth, _ = state_variables(env.runner.env.physics.positions(), info["forward"] + 1, keepers)
    np.testing.assert_allclose(obs, np.clip(truth, 0, env.observation_space.high), atol=1e-12)


def test_observation_names_are_the_state_variables_in_order():
  env = gymnasium.make("keepaway_mj/Keepaway-v6", keepers=4, takers=3, region=25.0)
  names_ = env.unwrapped.observation_names
  assert names_ == tuple(names(4, 3)) and len(names_) == env.observation_space.shape[0] == 19
  assert names_[:2] == ("dist(K1,C)", "dist(K1,K2)") and names_[-1] == "min_ang(K4,K1,T)"
  obs, info = env.reset(seed=1)
  k1 = env.unwrapped.runner.env.physics.positions()[info["forward"] + 1]
  assert obs[names_.index("dist(K1,C)")] == pytest.approx(np.hypot(*k1))
  assert env.get_wrapper_attr("observation_names") == names_


def test_numpy_numbers_work_wherever_python_ones_do():
  a = play(KeepawayEnv(keepers=np.int64(3), takers=np.int32(2), region=np.float32(20.0),
                       time_limit=np.float64(30.0)), np.int64(5))
  b = play(KeepawayEnv(time_limit=30.0), 5)
  np.testing.assert_array_equal(a[3], b[3])
  with pytest.raises(ValueError, match="seed"):
    KeepawayEnv().reset(seed=np.float64(1.0))
  with pytest.raises(ValueError, match="vision"):
    KeepawayEnv(vision=["full"])


def test_the_takers_strategy_is_chosen_by_name():
  # The same seeds and decisions against the 2001 takers play other episodes.
  def trace(strategy):
    env = KeepawayEnv(takers_strategy=strategy)
    return [play(env, seed)[3] for seed in range(3)]

  default, paper = trace("framework-2005"), trace("paper-2001")
  assert all(np.array_equal(a, b) for a, b in zip(default, trace("framework-2005")))
  assert not all(a.shape == b.shape and np.array_equal(a, b) for a, b in zip(default, paper))
  assert gymnasium.make("keepaway_mj/Keepaway-v6", takers_strategy="paper-2001").unwrapped.team \
      .takers_strategy == "paper-2001"
  with pytest.raises(ValueError, match="unknown taker strategy"):
    KeepawayEnv(takers_strategy="zone")


def test_a_gymnasium_env_copied_between_episodes_plays_on_alike():
  # The team's arrays are views into one record; a copy that parted them stood still forever.
  import copy
  env = KeepawayEnv()
  env.reset(seed=0)
  while not any(env.step(0)[2:4]):
    pass
  twin = copy.deepcopy(env)
  runs = []
  for e in (env, twin):
    obs, info = e.reset()
    run = [(obs, info["cycles"])]
    done = False
    while not done:
      obs, reward, terminated, truncated, info = e.step(1)
      run.append((obs, info["cycles"]))
      done = terminated or truncated
    runs.append(run)
  assert len(runs[0]) == len(runs[1]) > 1
  assert all(np.array_equal(a, b) and c == d for (a, c), (b, d) in zip(*runs))
