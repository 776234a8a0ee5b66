"""The same seed and actions give identical trajectories, even across processes."""

import hashlib
import subprocess
import sys

import numpy as np

from keepaway_mj import tasks

SCRIPT = """
import hashlib, sys
sys.path.insert(0, {tests!r})
from test_determinism import trajectory
print(hashlib.sha256(trajectory({seed}, {vision!r}).tobytes()).hexdigest())
"""


def random_actions(seed, players, cycles):
  """Seeded random valid actions: commands 0–3, power, direction and neck in [-1, 1]."""
  rng = np.random.default_rng(seed + 1000)
  return [{"command": rng.integers(0, 4, players), "power": rng.uniform(-1, 1, players),
           "direction": rng.uniform(-1, 1, players), "neck": rng.uniform(-1, 1, players)}
          for _ in range(cycles)]


def trajectory(seed, vision="full", cycles=400):
  """The state after every cycle of a run with seeded random actions, as one array."""
  env = tasks.load(seed=seed, vision=vision)
  env.reset()
  states = []
  for a in random_actions(seed, env.task.players, cycles):
    step = env.step(a)
    states.append(np.concatenate([env.physics.data.qpos, env.physics.data.qvel,
                                  step.observation["position"].ravel(),
                                  step.observation["self_neck"],
                                  [float(step.step_type)]]))
  return np.array(states)


def test_same_seed_same_trajectory():
  for vision in ("full", "limited", "quantised"):
    a = trajectory(5, vision)
    np.testing.assert_array_equal(a, trajectory(5, vision))
    assert np.abs(a[-1] - a[0]).max() > 1.0                 # the players moved


def test_different_seeds_give_different_trajectories():
  a, b = trajectory(5, cycles=50), trajectory(6, cycles=50)
  assert not np.array_equal(a, b)
  # The same actions with another seed differ too: starts and noise come from the seed.
  env_a, env_b = tasks.load(seed=1), tasks.load(seed=2)
  env_a.reset(), env_b.reset()
  for action in random_actions(0, 5, 20):
    env_a.step(action), env_b.step(action)
  assert not np.array_equal(env_a.physics.positions(), env_b.physics.positions())


def test_without_noise_only_the_start_depends_on_the_seed():
  envs = [tasks.load(seed=s, noise=False) for s in (1, 2)]
  for env in envs:
    env.reset()
    env.physics.set_positions(envs[0].physics.positions())
  for action in random_actions(3, 5, 30):
    for env in envs:
      env.task.referee.reset()
      env.step(action)
  np.testing.assert_array_equal(envs[0].physics.get_state(), envs[1].physics.get_state())


def test_same_seed_same_trajectory_across_processes():
  import os
  here = os.path.dirname(os.path.abspath(__file__))
  for vision in ("full", "quantised"):
    expected = hashlib.sha256(trajectory(9, vision).tobytes()).hexdigest()
    out = subprocess.run([sys.executable, "-c", SCRIPT.format(tests=here, seed=9, vision=vision)],
                         capture_output=True, text=True, check=True).stdout.split()[-1]
    assert out == expected


def test_different_seeds_give_different_starts():
  starts = set()
  for seed in range(10):
    env = tasks.load(seed=seed)
    env.reset()
    starts.add(env.physics.positions().round(6).tobytes())
  assert len(starts) == 10


def test_successive_episodes_differ():
  env = tasks.load(seed=0)
  first = env.reset()
  second = env.reset()
  assert not np.array_equal(first.observation["position"], second.observation["position"])


def test_kernel_records_of_one_size_share_one_dtype_object():
  # numba's dispatcher knows a record dtype by identity: an equal dtype in another object
  # costs a 2 µs comparison on every kernel call, more than most kernels' work.
  from keepaway_mj import constants
  from keepaway_mj.decisions.policy_space import Team
  a, b = tasks.load(seed=0), tasks.load(region=25.0, seed=1)
  team_a, team_b = Team(3, 2, 20.0, None), Team(3, 2, 25.0, None)
  assert constants.make(20.0).dtype is constants.make(25.0).dtype is a.physics.constants.dtype
  assert team_a.c.dtype is a.physics.constants.dtype
  assert a.physics.layout.dtype is b.physics.layout.dtype
  assert team_a.memory.dtype is team_b.memory.dtype
  assert team_a.world.record.dtype is team_b.world.record.dtype
