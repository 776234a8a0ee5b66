"""The full game at the cycle level as a PettingZoo `ParallelEnv`, a thin adapter over the task.

Needs the optional extra: `pip install keepaway-mj[pettingzoo]`.

Agents: keeper_0.., taker_0..  Each acts every cycle with its own row of the task's
action, as a dict: `command` (Discrete(4): 0 none, 1 dash, 2 turn, 3 kick), and
`power`, `direction`, `neck`, each a Box(-1, 1, ()) (×100 power, ×180°; see
`keepaway_mj.tasks.Keepaway`).  It observes its own row of the task's observation,
flattened: perceived positions and velocities of every object, visibility, age
(capped at NEVER_SEEN), then its own position, velocity, heading and neck angle.
Rewards are the task's (−1 keepers, +1 takers when the ball is taken or out).
Everyone terminates on taken or out and truncates at the time limit.
render_mode="rgb_array" renders the field through the overhead camera (needs
MUJOCO_GL=egl or osmesa; see `keepaway_mj.views.frames`).
"""

import functools
import numbers
from collections.abc import Mapping

import gymnasium
import numpy as np
from pettingzoo import ParallelEnv

from keepaway_mj import tasks
from keepaway_mj.adapters.checks import check_agents, check_render_mode
from keepaway_mj.play.game import Game
from keepaway_mj.tasks.keepaway import ACTION_FIELDS
from keepaway_mj.views import frames

NEVER_SEEN = 1e6        # the age reported for an object not yet seen (the task says inf)
OBSERVATION_KEYS = ("position", "velocity", "heading", "visible", "age", "self_position",
                    "self_velocity", "self_heading", "self_neck")


class KeepawayParallelEnv(ParallelEnv):
  """Every player of the keepaway task as a PettingZoo agent."""

  metadata = {"name": "keepaway_mj_v0", "render_modes": ["rgb_array"], "render_fps": frames.FPS}

  def __init__(self, keepers: int = Game.keepers, takers: int = Game.takers,
               region: float = Game.region, vision: str = Game.vision, noise: bool = Game.noise,
               time_limit: float = Game.time_limit, render_mode=None):
    check_render_mode(render_mode, self.metadata)
    self.render_mode = render_mode
    self._camera = frames.FieldCamera()
    # Every player is an agent here: the takers' strategy plays no part.
    self.game = Game(keepers, takers, region, vision, noise, time_limit)
    self._env = self.game.task()
    self.possible_agents = [f"keeper_{i}" for i in range(keepers)] + [
        f"taker_{j}" for j in range(takers)]
    self.agents = []
    objects = keepers + takers + 1
    self._size = objects * 7 + 6
    self._action = tasks.no_op(len(self.possible_agents))

  @functools.lru_cache(maxsize=None)
  def observation_space(self, agent):
    return gymnasium.spaces.Box(-np.inf, np.inf, (self._size,), np.float64)

  @functools.lru_cache(maxsize=None)
  def action_space(self, agent):
    unit = gymnasium.spaces.Box(-1.0, 1.0, (), np.float64)
    return gymnasium.spaces.Dict({"command": gymnasium.spaces.Discrete(4), "power": unit,
                                  "direction": unit, "neck": unit})

  def _observations(self, observation) -> dict:
    agents = len(self.possible_agents)
    rows = np.hstack([np.asarray(np.minimum(observation[key], NEVER_SEEN) if key == "age"
                                 else observation[key], float).reshape(agents, -1)
                      for key in OBSERVATION_KEYS])
    return {a: rows[i] for i, a in enumerate(self.possible_agents) if a in self.agents}

  def reset(self, seed=None, options=None):
    if seed is not None:
      # A fresh task, not just a fresh random stream: the coach carries the players'
      # headings over from the last episode, so only a new task repeats an episode.
      self._env = self.game.task(seed)
    self.agents = list(self.possible_agents)
    step = self._env.reset()
    return self._observations(step.observation), {a: {} for a in self.agents}

  def render(self):
    """The field now, as an (H, W, 3) uint8 frame, for render_mode="rgb_array"."""
    if self.render_mode is None:
      gymnasium.logger.warn('render() without a render_mode: pass render_mode="rgb_array"')
      return None
    return self._camera(self._env.physics)

  def close(self):
    self._camera.close()

  def _fill(self, actions) -> None:
    """Copies each agent's dict into the task's action arrays; raises ValueError naming it."""
    check_agents(actions, self.agents, "every cycle")
    for i, agent in enumerate(self.possible_agents):
      act = actions[agent]
      if not isinstance(act, Mapping) or set(act) != set(ACTION_FIELDS):
        got = sorted(map(str, act)) if isinstance(act, Mapping) else type(act).__name__
        raise ValueError(f"{agent}: an action must be a dict with keys {list(ACTION_FIELDS)}, "
                         f"got {got}")
      for key in ACTION_FIELDS:
        value = act[key]
        if np.ndim(value) != 0:
          raise ValueError(f"{agent}: {key} must be a scalar, got shape {np.shape(value)}")
        value = value.item() if type(value) is np.ndarray else value     # a masked one is refused
        if key == "command":
          if (isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral)
              or not 0 <= value <= 3):
            raise ValueError(f"{agent}: command must be an integer 0 (none), 1 (dash), 2 (turn) "
                             f"or 3 (kick), got {value!r}")
        elif (isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real)
              or not -1.0 <= value <= 1.0):
          raise ValueError(f"{agent}: {key} must be a finite number in [-1, 1], got {value!r}")
        self._action[key][i] = value

  def step(self, actions):
    if not self.agents:
      raise RuntimeError("the episode is over: call reset()")
    self._fill(actions)
    step = self._env.step(self._action)
    observations = self._observations(step.observation)
    rewards = {a: float(r) for a, r in zip(self.possible_agents, step.reward)}
    reason = self._env.task.end_reason
    terminated = {a: reason in ("taken", "out") for a in self.agents}
    truncated = {a: reason == "time" for a in self.agents}
    infos = {a: {"end_reason": reason, "cycle": self._env.task.cycle} for a in self.agents}
    if reason is not None:
      self.agents = []
    return observations, rewards, terminated, truncated, infos
