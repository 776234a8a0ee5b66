"""The PettingZoo adapter (the optional `pettingzoo` extra, installed by the test command)."""

import math
import pathlib

import gymnasium
import numpy as np
import pytest

pettingzoo = pytest.importorskip("pettingzoo")

from keepaway_mj import params  # noqa: E402
from keepaway_mj.adapters.pettingzoo_env import (FLAT_ACTION_NAMES, MAX_CYCLES,  # noqa: E402
                                                 KeepawayParallelEnv, speed_bound)
from keepaway_mj.tasks.keepaway import ACTION_FIELDS  # noqa: E402

AGENTS = ["keeper_0", "keeper_1", "keeper_2", "taker_0", "taker_1"]
ROOT = pathlib.Path(__file__).resolve().parent.parent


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


# keepaway_mj_v6: a cycle limit by default, finite observation bounds, flat actions.

def decoded(flat):
  """The dict action a flat one stands for, decoded here as the card describes it."""
  scores = len(FLAT_ACTION_NAMES) - 3
  return nothing(int(np.argmax(flat[:scores])), *map(float, flat[scores:]))


def test_a_random_rollout_with_the_defaults_ends_in_a_truncation_at_max_cycles():
  env = KeepawayParallelEnv()
  assert env.max_cycles == MAX_CYCLES == round(300.0 / params.TIMING.cycle_s)  # a server half
  obs, _ = env.reset(seed=0)
  rng = np.random.default_rng(0)
  for cycle in range(1, MAX_CYCLES + 1):
    obs, rewards, terms, truncs, infos = env.step(
        {a: nothing(int(rng.integers(4)), *rng.uniform(-1, 1, 3)) for a in env.agents})
    assert all(env.observation_space(a).contains(o) for a, o in obs.items())
    if not env.agents:
      break
  assert env.agents == [], "a random rollout with the defaults never ended"
  reason = infos["keeper_0"]["end_reason"]
  assert infos["keeper_0"]["cycle"] == cycle
  if reason == "max_cycles":       # a truncation, not a termination, and pays nothing
    assert cycle == MAX_CYCLES and all(truncs.values()) and not any(terms.values())
    assert set(rewards.values()) == {0.0}
  else:
    assert reason in ("taken", "out") and all(terms.values()) and not any(truncs.values())


@pytest.mark.parametrize("max_cycles,cycles,reason", [(3, 3, "max_cycles"), (10, 5, "time")])
def test_the_cycle_limit_and_the_time_limit_whichever_comes_first(max_cycles, cycles, reason):
  env = KeepawayParallelEnv(time_limit=0.5, max_cycles=max_cycles)
  for seed in (0, None):          # and again after a truncated episode
    env.reset(seed=seed)
    for cycle in range(1, 20):
      obs, rewards, terms, truncs, infos = env.step({a: nothing() for a in env.agents})
      if not env.agents:
        break
    assert cycle == cycles and infos["taker_0"]["end_reason"] == reason
    assert all(truncs.values()) and not any(terms.values()) and len(obs) == len(AGENTS)


def test_v0s_unbounded_observation_and_endless_episode_are_arguments():
  env = KeepawayParallelEnv(vision="limited", max_cycles=None, bounded=False)
  assert not np.isfinite(env.observation_space("keeper_0").low).any()
  obs, _ = env.reset(seed=0)
  ages = env.observation_names.index("age.ball"), env.observation_names.index("age.taker_1")
  bounded = KeepawayParallelEnv(vision="limited").reset(seed=0)[0]
  # The same game; a never-seen object is NEVER_SEEN old there, the confidence horizon here.
  raw = env._env.task.get_observation(None)["age"]
  never = [i for i, age in zip(range(ages[0], ages[1] + 1), raw[0]) if np.isinf(age)]
  assert never, "keeper_0 sees everything at the start"
  assert all(obs["keeper_0"][i] == 1e6 for i in never)
  assert all(bounded["keeper_0"][i] == params.FRAMEWORK.confidence_cycles for i in never)
  for _ in range(MAX_CYCLES + 1):      # a standing game past the default limit
    env.step({a: nothing() for a in env.agents})
  assert env.agents == AGENTS


def test_the_observation_bounds_come_from_the_field_and_the_physics():
  env = KeepawayParallelEnv(region=25.0)
  space, names = env.observation_space("keeper_0"), env.observation_names
  assert space.shape == (len(names),) == (48,) and np.isfinite([space.low, space.high]).all()
  bound = dict(zip(names, space.high))
  assert bound["position.ball.x"] == bound["self_position.y"] == 25.0
  assert bound["velocity.ball.x"] == pytest.approx(0.94 * 2.7 * (1 + 0.05))
  assert bound["velocity.taker_1.y"] == bound["self_velocity.x"] == pytest.approx(
      0.4 * 1.0 * (1 + 0.1))
  assert bound["heading.keeper_2"] == math.pi and bound["self_neck"] == math.pi / 2
  assert bound["visible.ball"] == 1 and bound["age.ball"] == params.FRAMEWORK.confidence_cycles
  assert dict(zip(names, space.low))["age.ball"] == 0.0


def test_a_dashing_player_stays_within_its_speed_bound_and_is_clipped_at_the_box():
  # keeper_0 dashes at full power, straight on, with the movement noise: the noise takes
  # it past decay·speed_max, never past the bound; it runs out of the box and is clipped.
  env = KeepawayParallelEnv(max_cycles=None)
  raw = KeepawayParallelEnv(max_cycles=None, bounded=False)
  env.reset(seed=1), raw.reset(seed=1)
  names = env.observation_names
  vx, x = names.index("self_velocity.x"), names.index("self_position.x")
  high = env.observation_space("keeper_0").high
  speeds = []
  for _ in range(150):
    actions = {a: nothing() for a in AGENTS}
    actions["keeper_0"] = nothing(command=1, power=1.0)
    obs, *_ = env.step(actions)
    seen, *_ = raw.step(actions)
    speeds.append(np.hypot(*seen["keeper_0"][vx:vx + 2]))
    assert env.observation_space("keeper_0").contains(obs["keeper_0"])
  assert params.PLAYER.decay * params.PLAYER.speed_max < max(speeds) <= speed_bound(params.PLAYER)
  assert abs(seen["keeper_0"][x]) > 40.0 and abs(obs["keeper_0"][x]) == high[x] == 20.0
  np.testing.assert_array_equal(obs["keeper_0"], np.clip(seen["keeper_0"], -high, high))


@pytest.mark.parametrize("vision", ["full", "limited", "quantised"])
def test_supersuits_normalize_obs_scales_every_observation_into_0_1(vision):
  ss = pytest.importorskip("supersuit")
  env = ss.normalize_obs_v0(KeepawayParallelEnv(vision=vision, actions="flat"))
  obs, _ = env.reset(seed=2)
  rng = np.random.default_rng(2)
  for _ in range(300):
    assert all(0.0 <= o.min() and o.max() <= 1.0 for o in obs.values())
    obs, *_ = env.step({a: rng.uniform(-1, 1, 7).astype(np.float32) for a in env.agents})
    if not env.agents:
      obs, _ = env.reset()


@pytest.mark.parametrize("actions", ["dict", "flat"])
def test_supersuits_vector_wrappers_step_it_through_episode_ends(actions):
  ss = pytest.importorskip("supersuit")
  envs = ss.pettingzoo_env_to_vec_env_v1(KeepawayParallelEnv(actions=actions, max_cycles=20))
  envs = ss.concat_vec_envs_v1(envs, 2, num_cpus=0, base_class="gymnasium")
  obs, _ = envs.reset(seed=0)
  assert obs.shape == (10, 48)
  rng = np.random.default_rng(0)
  ends = 0
  for _ in range(45):
    flat = rng.uniform(-1, 1, (10, 7)).astype(np.float32)
    batch = flat if actions == "flat" else {
        "command": flat[:, :4].argmax(axis=1), **{k: flat[:, 3 + i].astype(float)
                                                  for i, k in enumerate(ACTION_FIELDS) if i}}
    obs, rewards, terminations, truncations, infos = envs.step(batch)
    ends += int((terminations | truncations).sum())
    assert obs.shape == (10, 48) and np.isfinite(obs).all()
  assert ends >= 20          # both games ended twice or more, every agent with them


def test_flat_actions_pass_pettingzoos_api_and_seed_tests():
  from pettingzoo.test import parallel_api_test, parallel_seed_test
  env = KeepawayParallelEnv(actions="flat")
  space = env.action_space("keeper_0")
  assert space == gymnasium.spaces.Box(-1.0, 1.0, (7,), np.float32) and len(FLAT_ACTION_NAMES) == 7
  parallel_api_test(env, num_cycles=400)
  parallel_seed_test(lambda: KeepawayParallelEnv(actions="flat", vision="limited"),
                     num_cycles=200)


def test_a_flat_action_plays_the_dict_action_it_decodes_to():
  flat, rows = KeepawayParallelEnv(actions="flat"), KeepawayParallelEnv()
  a, _ = flat.reset(seed=5)
  b, _ = rows.reset(seed=5)
  rng = np.random.default_rng(5)
  zeros = {agent: np.zeros(7, np.float32) for agent in AGENTS}      # no command at all
  assert decoded(zeros["keeper_0"]) == nothing()
  for cycle in range(200):
    actions = zeros if cycle % 7 == 0 else {
        agent: rng.uniform(-1, 1, 7).astype(np.float32) for agent in AGENTS}
    a, *_ = flat.step(actions)
    b, *_ = rows.step({agent: decoded(act) for agent, act in actions.items()})
    assert all(np.array_equal(a[agent], b[agent]) for agent in b)
    if not rows.agents:
      break
  assert flat.agents == rows.agents


@pytest.mark.parametrize("bad,word", [
    (np.zeros(6), "shape"),
    (np.zeros((7, 1)), "shape"),
    (0.5, "shape"),
    ([0.0] * 4, "shape"),
    ({"command": 1, "power": 0.0, "direction": 0.0, "neck": 0.0}, "shape"),
    (None, "shape"),
    ([[0.0] * 7, [0.0]], "shape"),
    (np.r_[np.zeros(4), 1.5, 0, 0], r"entry 4 \(power\)"),
    (np.r_[np.zeros(5), np.nan, 0], r"entry 5 \(direction\).*nan"),
    (np.r_[np.zeros(6), -np.inf], r"entry 6 \(neck\)"),
    (np.r_[-1.01, np.zeros(6)], r"entry 0 \(score_none\)"),
    (np.zeros(7, bool), "real numbers"),
    (np.zeros(7, complex), "real numbers"),
    (np.array(["0"] * 7), "real numbers"),
    (np.ma.masked_array(np.zeros(7), mask=True), "masked"),
])
def test_a_bad_flat_action_names_the_agent_and_changes_nothing(bad, word):
  env = KeepawayParallelEnv(actions="flat")
  env.reset(seed=0)
  state = env._env.physics.data.qpos.copy(), env._env.task.cycle
  actions = {a: np.zeros(7, np.float32) for a in AGENTS}
  actions["keeper_0"] = np.r_[0, 1, 0, 0, 1, 0, 0]      # checked and fine, never carried out
  actions["taker_1"] = bad
  with pytest.raises(ValueError, match=f"taker_1: .*{word}"):
    env.step(actions)
  np.testing.assert_array_equal(env._env.physics.data.qpos, state[0])
  assert env._env.task.cycle == state[1]
  env.step({a: [0, 0, 0, 1, -1, 1, 0.5] for a in AGENTS})      # still usable; lists will do


@pytest.mark.parametrize("kwargs,word", [
    ({"max_cycles": 0}, "max_cycles"), ({"max_cycles": 2.5}, "max_cycles"),
    ({"max_cycles": True}, "max_cycles"), ({"max_cycles": "10"}, "max_cycles"),
    ({"actions": "box"}, "actions"), ({"actions": None}, "actions"),
    ({"bounded": "yes"}, "bounded"), ({"bounded": 1}, "bounded"),
])
def test_bad_arguments_are_refused(kwargs, word):
  with pytest.raises(ValueError, match=word):
    KeepawayParallelEnv(**kwargs)


def test_the_card_tells_the_version_and_the_defaults_the_code_has():
  card = (ROOT / "docs" / "envs" / "pettingzoo.md").read_text()
  from keepaway_mj.adapters.keepers_env import KeepersParallelEnv
  for name in (KeepawayParallelEnv.metadata["name"], KeepersParallelEnv.metadata["name"]):
    assert f"`{name}`" in card
  assert KeepawayParallelEnv.metadata["name"] == "keepaway_mj_v6"
  assert f"max_cycles` = {MAX_CYCLES:,} cycles by default" in card
  flat = card[card.index('actions="flat"`: one'):]            # the flat action's table, in order
  places = [flat.find(f"`{name}`") for name in FLAT_ACTION_NAMES]
  assert -1 not in places and places == sorted(places)
