"""The full game at the cycle level as a PettingZoo `ParallelEnv`, a thin adapter over the task.

Needs the optional extra: `pip install keepaway-mj[pettingzoo]`.

Agents: keeper_0.., taker_0..  Each acts every cycle with the task's low-level
`Box(5)` command [dash_x, dash_y, kick_x, kick_y, turn] and observes its own row of the
task's observation, flattened: perceived positions and velocities of every object,
visibility, age (capped at NEVER_SEEN), then its own position, velocity and heading.
Rewards are the task's (−1 keepers, +1 takers when the ball is taken or out).
Everyone terminates on taken or out and truncates at the time limit.
"""

import functools
import math

import gymnasium
import numpy as np
from pettingzoo import ParallelEnv

from keepaway_mj import params, tasks

NEVER_SEEN = 1e6        # the age reported for an object not yet seen (the task says inf)
OBSERVATION_KEYS = ("position", "velocity", "visible", "age", "self_position", "self_velocity",
                    "self_heading")


class KeepawayParallelEnv(ParallelEnv):
  """Every player of the keepaway task as a PettingZoo agent."""

  metadata = {"name": "keepaway_mj_v0", "render_modes": []}

  def __init__(self, keepers: int = 3, takers: int = 2, region: float = params.COACH.region,
               vision: str = "full", noise: bool = True, time_limit: float = math.inf):
    self._env = tasks.load(keepers=keepers, takers=takers, region=region, vision=vision,
                           noise=noise, time_limit=time_limit, seed=None)
    self.possible_agents = [f"keeper_{i}" for i in range(keepers)] + [
        f"taker_{j}" for j in range(takers)]
    self.agents = []
    objects = keepers + takers + 1
    self._size = objects * 6 + 5

  @functools.lru_cache(maxsize=None)
  def observation_space(self, agent):
    return gymnasium.spaces.Box(-np.inf, np.inf, (self._size,), np.float64)

  @functools.lru_cache(maxsize=None)
  def action_space(self, agent):
    return gymnasium.spaces.Box(-1.0, 1.0, (5,), np.float64)

  def _observations(self, observation) -> dict:
    age = np.minimum(observation["age"], NEVER_SEEN)
    rows = np.hstack([observation["position"].reshape(len(age), -1),
                      observation["velocity"].reshape(len(age), -1),
                      observation["visible"].astype(float), age,
                      observation["self_position"], observation["self_velocity"],
                      observation["self_heading"][:, None]])
    return {a: rows[i] for i, a in enumerate(self.possible_agents) if a in self.agents}

  def reset(self, seed=None, options=None):
    if seed is not None:
      self._env.task.random = np.random.default_rng(seed)
    self.agents = list(self.possible_agents)
    step = self._env.reset()
    return self._observations(step.observation), {a: {} for a in self.agents}

  def step(self, actions):
    if not self.agents:
      raise RuntimeError("the episode is over: call reset()")
    missing = [a for a in self.agents if a not in actions]
    if missing:
      raise ValueError(f"no action for {missing}; every live agent acts every cycle")
    step = self._env.step(np.array([actions[a] for a in self.possible_agents], float))
    observations = self._observations(step.observation)
    rewards = {a: float(r) for a, r in zip(self.possible_agents, step.reward)}
    reason = self._env.task.end_reason
    terminated = {a: reason in ("taken", "out") for a in self.agents}
    truncated = {a: reason == "time" for a in self.agents}
    infos = {a: {"end_reason": reason, "cycle": self._env.task.cycle} for a in self.agents}
    if reason is not None:
      self.agents = []
    return observations, rewards, terminated, truncated, infos
