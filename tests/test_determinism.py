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


def trajectory(seed, vision="full", cycles=400):
  """The state after every cycle of a run with seeded random actions, as one array."""
  env = tasks.load(seed=seed, vision=vision)
  actions = np.random.default_rng(seed + 1000).uniform(-1, 1, (cycles, env.task.players, 5))
  env.reset()
  states = []
  for a in actions:
    step = env.step(a)
    states.append(np.concatenate([env.physics.data.qpos, env.physics.data.qvel,
                                  step.observation["position"].ravel()]))
  return np.array(states)


def test_same_seed_same_trajectory():
  np.testing.assert_array_equal(trajectory(5), trajectory(5))
  np.testing.assert_array_equal(trajectory(5, "limited"), trajectory(5, "limited"))


def test_same_seed_same_trajectory_across_processes():
  import os
  here = os.path.dirname(os.path.abspath(__file__))
  for vision in ("full", "limited"):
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
