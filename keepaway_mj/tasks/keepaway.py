"""The keepaway task: the server's commands and noise, the coach, and vision.

Built on dm_control's suite-style `control.Environment` rather than composer: on
this model a suite step costs ≈ 65–85 µs against composer's ≈ 170–200 µs before
any observable, and the 1000×-real-time target leaves ≈ 100 µs per cycle for
physics, vision and the players together.
"""

import math
import numbers

import numpy as np
from dm_control.rl import control
from dm_env import specs
from numba import njit

from keepaway_mj import field, params
from keepaway_mj.registry import Registry
from keepaway_mj.tasks.coach import CornerStart, Referee
from keepaway_mj.tasks.physics import Physics
from keepaway_mj.tasks.vision import VISIONS, observation_spec

ACTION_FIELDS = ("dash_x", "dash_y", "kick_x", "kick_y", "turn")
END_REASONS = ("taken", "out", "time")
_NO_NOISE = np.empty((0, 2))

DEFAULTS = dict(keepers=3, takers=2, region=params.COACH.region, vision="full",
                noise=True, seed=None, time_limit=math.inf)
TASKS = Registry("task", {
    "keepaway_3v2": {},
    "keepaway_3v2_limited": {"vision": "limited"},
    "keepaway_4v3": {"keepers": 4, "takers": 3, "region": 25.0},
})


@njit(cache=True)
def _within_unit(a):
  """Whether every entry is in [-1, 1] (False for NaN)."""
  for x in a.flat:
    if not abs(x) <= 1.0:
      return False
  return True


class Keepaway(control.Task):
  """K keepers hold the ball in a square region against T takers.

  Actions are one [dash_x, dash_y, kick_x, kick_y, turn] row per player, keepers
  first, in the world frame and in [-1, 1]; see `parse_action`.  Rewards are one
  value per player: −1 for keepers and +1 for takers on the step that ends an
  episode by "taken" or "out", 0 otherwise (a time-limit end is a truncation, not
  a loss, so it pays 0).
  """

  def __init__(self, keepers, takers, region, vision, noise, seed, time_limit):
    self.config = dict(keepers=keepers, takers=takers, region=float(region), vision=vision,
                       noise=noise, seed=seed, time_limit=float(time_limit))
    self.keepers, self.takers = keepers, takers
    self.players = keepers + takers
    self.noise = noise
    self.random = np.random.default_rng(seed)
    self.start = CornerStart(keepers, takers, region)
    self.referee = Referee(keepers, region)
    self._vision = VISIONS[vision](self.players)
    cycles = time_limit / params.TIMING.cycle_s
    self.time_limit_cycles = math.inf if math.isinf(cycles) else max(1, round(cycles))
    self.cycle = 0
    self.end_reason = None
    self._observation = None

  def initialize_episode(self, physics):
    """The coach's reset: players in their corners, the ball at rest near a keeper."""
    positions, headings = self.start(self.random)
    velocities = np.zeros_like(positions)
    physics.set_positions(positions)
    physics.set_velocities(velocities)
    physics.set_headings(headings)
    physics.set_dash_forces(np.zeros((self.players, 2)))
    self.referee.reset()
    self.cycle = 0
    self.end_reason = None
    self._observation = self._vision.reset(self.random, positions, velocities, headings)

  def parse_action(self, action) -> np.ndarray:
    """Returns `action` as a (players, 5) float array, or raises ValueError saying why."""
    try:
      a = np.asarray(action, dtype=np.float64)
    except (TypeError, ValueError) as e:
      raise ValueError(f"action must be numeric, one row of {list(ACTION_FIELDS)} per "
                       f"player: {e}") from None
    if a.shape != (self.players, 5):
      raise ValueError(
          f"action must have shape ({self.players}, 5): one {list(ACTION_FIELDS)} row per "
          f"player, keepers first, then takers; got shape {a.shape}")
    # One pass catches NaN, inf and out-of-range values; explain only on failure.
    if not _within_unit(a):
      player, column = np.argwhere(~(np.abs(a) <= 1.0))[0]
      kind = "finite" if not np.isfinite(a[player, column]) else "in [-1, 1]"
      raise ValueError(f"action[{player}] ({physics_name(self, player)}) "
                       f"{ACTION_FIELDS[column]} must be {kind}, got {a[player, column]!r}")
    return a

  def before_step(self, action, physics):
    """Applies the players' commands, the speed caps and the movement noise."""
    action = self.parse_action(action)   # before any draw, so a bad action changes nothing
    noise = self.random.random((self.players + 1, 2)) if self.noise else _NO_NOISE
    physics.apply_commands(action, noise)

  def after_step(self, physics):
    """Runs the referee and the players' vision on the new state."""
    self.cycle += 1
    pos, vel, heading = physics.state()
    self.end_reason = self.referee(pos)
    if self.end_reason is None and self.cycle >= self.time_limit_cycles:
      self.end_reason = "time"
    self._observation = self._vision.observe(self.cycle, pos, vel, heading)

  def get_observation(self, physics):
    return self._observation

  def get_reward(self, physics):
    reward = np.zeros(self.players)
    if self.end_reason in ("taken", "out"):
      reward[:self.keepers] = -1.0
      reward[self.keepers:] = 1.0
    return reward

  def get_termination(self, physics):
    """Discount 0 when the ball is taken or out, 1 at the time limit, else None."""
    if self.end_reason is None:
      return None
    return 1.0 if self.end_reason == "time" else 0.0

  def action_spec(self, physics):
    return specs.BoundedArray((self.players, 5), np.float64, -1.0, 1.0, name="action")

  def observation_spec(self, physics):
    return observation_spec(self.players)

  def reward_spec(self):
    return specs.Array((self.players,), np.float64, name="reward")


def physics_name(task: Keepaway, player: int) -> str:
  """The body name of player index `player`."""
  return f"keeper_{player}" if player < task.keepers else f"taker_{player - task.keepers}"


class Environment(control.Environment):
  """`control.Environment` with a per-player reward spec and actions always checked."""

  def step(self, action):
    if self._reset_next_step:
      # The action is ignored on a resetting step, but a malformed one is still an error.
      self._task.parse_action(action)
    return super().step(action)

  def reward_spec(self):
    return self._task.reward_spec()


def _check_config(config) -> None:
  """Raises ValueError naming the first bad override."""
  field.check_size(config["keepers"], config["takers"], config["region"])
  if config["vision"] not in VISIONS:
    raise ValueError(f"vision must be one of {sorted(VISIONS)}, got {config['vision']!r}")
  if not isinstance(config["noise"], (bool, np.bool_)):
    raise ValueError(f"noise must be True or False, got {config['noise']!r}")
  seed = config["seed"]
  if seed is not None and (isinstance(seed, (bool, np.bool_))
                           or not isinstance(seed, numbers.Integral) or seed < 0):
    raise ValueError(f"seed must be a non-negative integer or None, got {seed!r}")
  limit = config["time_limit"]
  if (isinstance(limit, (bool, np.bool_)) or not isinstance(limit, numbers.Real)
      or not limit > 0):
    raise ValueError(f"time_limit must be a positive number of seconds (or inf), got {limit!r}")


def load(name: str = "keepaway_3v2", **overrides) -> Environment:
  """Returns the named keepaway task as a `dm_env.Environment`.

  Args:
    name: one of `TASKS`.
    **overrides: any of keepers, takers, region (m), vision ("full" or "limited"),
      noise (bool), seed (int or None), time_limit (s, default unlimited).

  Raises:
    ValueError: for an unknown name or override, or a value out of range.
  """
  if name not in TASKS:
    raise ValueError(f"unknown task {name!r}; known tasks: {', '.join(TASKS)}")
  unknown = sorted(set(overrides) - set(DEFAULTS))
  if unknown:
    raise ValueError(f"unknown override(s) {', '.join(map(repr, unknown))}; "
                     f"known: {', '.join(DEFAULTS)}")
  config = {**DEFAULTS, **TASKS[name], **overrides}
  _check_config(config)
  config["keepers"], config["takers"] = int(config["keepers"]), int(config["takers"])
  config["noise"] = bool(config["noise"])
  physics = Physics.from_xml_string(
      field.build(config["keepers"], config["takers"], float(config["region"])))
  task = Keepaway(**config)
  return Environment(physics, task, time_limit=math.inf,
                     n_sub_steps=params.TIMING.substeps, legacy_step=False)
