"""The full game at the cycle level as a PettingZoo `ParallelEnv`, a thin adapter over the task.

Needs the optional extra: `pip install keepaway-mj[pettingzoo]`.  The environment card,
`docs/envs/pettingzoo.md`, has the tables; in short:

Agents: keeper_0 .., taker_0 ..; each acts every cycle with its own row of the task's action
(`keepaway_mj.tasks.Keepaway`).

Action: actions="dict" (the default) takes a dict: `command` (Discrete(4): 0 none, 1 dash,
2 turn, 3 kick) and `power`, `direction`, `neck`, each a Box(-1, 1, ()) (×100 power, ×180°).
actions="flat" takes one Box(-1, 1, (7,), float32): four command scores, of which the highest
picks the command (ties to the first, so zeros are "none"), then power, direction and neck;
`FLAT_ACTION_NAMES` names them.

Observation: its own row of the task's observation, flattened (`observation_names`): perceived
positions and velocities of every object, headings, visibility and age, then its own
position, velocity, heading and neck.  bounded=True (the default) gives a finite Box from
the field and the physics (`observation_bounds`) and clips to it; bounded=False gives v0's
unbounded Box, ages capped at NEVER_SEEN.

Rewards: the task's (−1 keepers, +1 takers when the ball is taken or out, else 0).

Episode end: everyone terminates on "taken" or "out" and truncates at the game's time_limit
("time") or after max_cycles cycles ("max_cycles"; default MAX_CYCLES, None for none).

Infos: `end_reason` (None in play, then "taken", "out", "time" or "max_cycles") and `cycle`.

Rendering: render_mode="rgb_array" renders the field through the overhead camera (needs
MUJOCO_GL=egl or osmesa; see `keepaway_mj.views.frames`).
"""

import functools
import math
import numbers
from collections.abc import Mapping

import gymnasium
import numpy as np
from pettingzoo import ParallelEnv

from keepaway_mj import params, tasks
from keepaway_mj.adapters.checks import (check_agents, check_flat_action, check_max_cycles,
                                         check_render_mode)
from keepaway_mj.play.game import Game
from keepaway_mj.server import COMMANDS
from keepaway_mj.tasks.keepaway import ACTION_FIELDS
from keepaway_mj.views import frames

NEVER_SEEN = 1e6        # bounded=False: the age of an object not yet seen (the task says inf)
OBSERVATION_KEYS = ("position", "velocity", "heading", "visible", "age", "self_position",
                    "self_velocity", "self_heading", "self_neck")
ACTION_TYPES = ("dict", "flat")
FLAT_ACTION_NAMES = tuple(f"score_{name}" for name in COMMANDS) + ACTION_FIELDS[1:]
# The soccer server's default half, which the keepaway framework switches off: the longest
# stretch of play the server knows, twenty times a learned 3v2 team's mean episode (about
# 15 s), so it seldom cuts good play, and it ends every random rollout.
MAX_CYCLES = round(params.COACH.half_time_s / params.TIMING.cycle_s)


def speed_bound(body: params.Body) -> float:
  """The fastest stored speed one cycle leaves (m/cycle): the speed cap, the most movement noise
  can add to it (a length of at most rand·|v|), then the decay."""
  return body.decay * body.speed_max * (1.0 + body.rand)


def observation_bounds(keepers: int, takers: int, region: float) -> np.ndarray:
  """(2, 7·objects + 6): the low and high of each entry of a bounded observation row.

  Positions lie in the square of side 2·region about the region's centre: the ball ends the
  episode within a cycle of leaving the region, the skills keep the players near it, and only
  a player more than half a region outside is clipped (its position then still says which
  way the region lies).  Velocities are bounded per object by `speed_bound`, headings by ±π,
  the neck by the server's ±neck_max, ages by the framework's confidence horizon (an object
  unseen that long has confidence 0, so never-seen reads as that too).
  """
  players = keepers + takers
  objects = players + 1
  player, neck = speed_bound(params.PLAYER), math.radians(params.TURN.neck_max_deg)
  speed = np.repeat(np.r_[speed_bound(params.BALL), np.full(players, player)], 2)   # x and y
  age = params.FRAMEWORK.confidence_cycles
  high = np.concatenate([np.full(2 * objects, float(region)), speed, np.full(objects, np.pi),
                         np.ones(objects), np.full(objects, age),
                         [region, region, player, player, np.pi, neck]])
  low = -high
  low[5 * objects:7 * objects] = 0.0          # visible and age
  return np.stack([low, high])


class KeepawayParallelEnv(ParallelEnv):
  """Every player of the keepaway task as a PettingZoo agent, acting every cycle."""

  metadata = {"name": "keepaway_mj_v6", "render_modes": ["rgb_array"], "render_fps": frames.FPS}

  def __init__(self, keepers: int = Game.keepers, takers: int = Game.takers,
               region: float = Game.region, vision: str = Game.vision, noise: bool = Game.noise,
               time_limit: float = Game.time_limit, render_mode=None,
               max_cycles: int | None = MAX_CYCLES, actions: str = "dict", bounded: bool = True):
    check_render_mode(render_mode, self.metadata)
    if not isinstance(actions, str) or actions not in ACTION_TYPES:
      raise ValueError(f"actions must be one of {list(ACTION_TYPES)}, got {actions!r}")
    if not isinstance(bounded, (bool, np.bool_)):
      raise ValueError(f"bounded must be True or False, got {bounded!r}")
    # PettingZoo's name: its api test sets it to the cycles it plays.
    self.max_cycles = check_max_cycles(max_cycles)
    self.render_mode = render_mode
    self.actions, self.bounded = actions, bool(bounded)
    self._camera = frames.FieldCamera()
    # Every player is an agent here: the takers' strategy plays no part.
    self.game = Game(keepers, takers, region, vision, noise, time_limit)
    self._env = self.game.task()
    task = self._env.task            # its settings checked, and in Python types
    self.possible_agents = [f"keeper_{i}" for i in range(task.keepers)] + [
        f"taker_{j}" for j in range(task.takers)]
    self.agents = []
    self._bounds = observation_bounds(task.keepers, task.takers, task.config["region"])
    self._action = tasks.no_op(len(self.possible_agents))

  @property
  def observation_names(self) -> tuple:
    """The name of each entry of an observation row, in order."""
    objects = ["ball", *self.possible_agents]
    return tuple(
        [f"position.{o}.{axis}" for o in objects for axis in "xy"]
        + [f"velocity.{o}.{axis}" for o in objects for axis in "xy"]
        + [f"{key}.{o}" for key in ("heading", "visible", "age") for o in objects]
        + ["self_position.x", "self_position.y", "self_velocity.x", "self_velocity.y",
           "self_heading", "self_neck"])

  @functools.lru_cache(maxsize=None)
  def observation_space(self, agent):
    if self.bounded:
      return gymnasium.spaces.Box(self._bounds[0], self._bounds[1], dtype=np.float64)
    return gymnasium.spaces.Box(-np.inf, np.inf, self._bounds.shape[1:], np.float64)

  @functools.lru_cache(maxsize=None)
  def action_space(self, agent):
    if self.actions == "flat":
      return gymnasium.spaces.Box(-1.0, 1.0, (len(FLAT_ACTION_NAMES),), np.float32)
    unit = gymnasium.spaces.Box(-1.0, 1.0, (), np.float64)
    return gymnasium.spaces.Dict({"command": gymnasium.spaces.Discrete(len(COMMANDS)),
                                  "power": unit, "direction": unit, "neck": unit})

  def _observations(self, observation) -> dict:
    agents = len(self.possible_agents)
    cap = not self.bounded
    rows = np.hstack([np.asarray(np.minimum(observation[key], NEVER_SEEN) if cap and key == "age"
                                 else observation[key], float).reshape(agents, -1)
                      for key in OBSERVATION_KEYS])
    if self.bounded:
      rows = np.clip(rows, self._bounds[0], self._bounds[1])   # inf ages to the horizon too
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
    """Copies every agent's action into the task's action arrays once all are checked;
    raises ValueError naming the first bad one."""
    check_agents(actions, self.agents, "every cycle")
    given = [actions[agent] for agent in self.possible_agents]
    if self.actions == "flat":
      flat, scores = self._flat(given), len(COMMANDS)
      self._action["command"][:] = flat[:, :scores].argmax(axis=1)    # ties to the first
      for j, key in enumerate(ACTION_FIELDS[1:]):
        self._action[key][:] = flat[:, scores + j]
      return
    rows = [self._dict(agent, act) for agent, act in zip(self.possible_agents, given)]
    for i, row in enumerate(rows):
      for key, value in zip(ACTION_FIELDS, row):
        self._action[key][i] = value

  def _flat(self, given: list) -> np.ndarray:
    """(agents, 7): the flat actions, checked at once in the usual case, else one by one
    (which names the fault)."""
    size = len(FLAT_ACTION_NAMES)
    if all(type(a) is np.ndarray and a.shape == (size,) and a.dtype.kind == "f" for a in given):
      flat = np.stack(given)
      if ((flat >= -1.0) & (flat <= 1.0)).all():
        return flat
    return np.stack([check_flat_action(act, FLAT_ACTION_NAMES, f"{agent}: ")
                     for agent, act in zip(self.possible_agents, given)])

  @staticmethod
  def _dict(agent, act) -> tuple:
    """A dict action's (command, power, direction, neck)."""
    if not isinstance(act, Mapping) or set(act) != set(ACTION_FIELDS):
      got = sorted(map(str, act)) if isinstance(act, Mapping) else type(act).__name__
      raise ValueError(f"{agent}: an action must be a dict with keys {list(ACTION_FIELDS)}, "
                       f"got {got}")
    row = []
    for key in ACTION_FIELDS:
      value = act[key]
      if np.ndim(value) != 0:
        raise ValueError(f"{agent}: {key} must be a scalar, got shape {np.shape(value)}")
      value = value.item() if type(value) is np.ndarray else value     # a masked one is refused
      if key == "command":
        if (isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral)
            or not 0 <= value < len(COMMANDS)):
          raise ValueError(f"{agent}: command must be an integer 0 (none), 1 (dash), 2 (turn) "
                           f"or 3 (kick), got {value!r}")
      elif (isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real)
            or not -1.0 <= value <= 1.0):
        raise ValueError(f"{agent}: {key} must be a finite number in [-1, 1], got {value!r}")
      row.append(value)
    return tuple(row)

  def step(self, actions):
    if not self.agents:
      raise RuntimeError("the episode is over: call reset()")
    self._fill(actions)
    step = self._env.step(self._action)
    observations = self._observations(step.observation)
    rewards = {a: float(r) for a, r in zip(self.possible_agents, step.reward)}
    task = self._env.task
    reason = task.end_reason
    if reason is None and self.max_cycles is not None and task.cycle >= self.max_cycles:
      reason = "max_cycles"
    terminated = {a: reason in ("taken", "out") for a in self.agents}
    truncated = {a: reason in ("time", "max_cycles") for a in self.agents}
    infos = {a: {"end_reason": reason, "cycle": task.cycle} for a in self.agents}
    if reason is not None:
      self.agents = []
    return observations, rewards, terminated, truncated, infos
