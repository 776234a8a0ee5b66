"""The keepaway task: the server's commands and noise, the coach, and vision.

Built on dm_control's suite-style `control.Environment` rather than composer: on
this model a suite step costs ≈ 65–85 µs against composer's ≈ 170–200 µs before
any observable, and the 1000×-real-time target leaves ≈ 100 µs per cycle for
physics, vision and the players together.
"""

import collections
import math
import numbers
from collections.abc import Mapping

import dm_env
import mujoco
import numpy as np
from dm_control.rl import control
from dm_env import specs

from keepaway_mj import field, params
from keepaway_mj.kernels import kernel
from keepaway_mj.registry import Registry
from keepaway_mj.server import COMMANDS
from keepaway_mj.tasks import coach
from keepaway_mj.tasks.coach import CornerStart, Referee
from keepaway_mj.tasks.physics import Physics
from keepaway_mj.tasks.vision import VISIONS, observation_spec

ACTION_FIELDS = ("command", "power", "direction", "neck")
_NO_NOISE = np.empty(0)
_INT, _FLOAT = np.dtype(np.int64), np.dtype(np.float64)

DEFAULTS = dict(keepers=3, takers=2, region=params.COACH.region, vision="full",
                noise=True, seed=None, time_limit=math.inf)
TASKS = Registry("task", {
    "keepaway_3v2": {},
    "keepaway_3v2_limited": {"vision": "limited"},
    "keepaway_3v2_quantised": {"vision": "quantised"},
    "keepaway_4v3": {"keepers": 4, "takers": 3, "region": 25.0},
    "keepaway_5v4": {"keepers": 5, "takers": 4, "region": 30.0},
})


@kernel
def _first_bad(a, low, high):
  """Index of the first entry outside [low, high] (or NaN), or −1."""
  for i in range(a.shape[0]):
    if not low <= a[i] <= high:
      return i
  return -1


LAST_COMMAND = len(COMMANDS) - 1
_NAMED = [f"{i} ({name})" for i, name in enumerate(COMMANDS)]
_COMMAND_NAMES = ", ".join(_NAMED[:-1]) + " or " + _NAMED[-1]      # "0 (none), ... or 3 (kick)"


@kernel
def _all_valid(command, power, direction, neck, last_command):
  """Whether every command is 0..last_command and every other entry in [-1, 1] (so not NaN)."""
  for i in range(command.shape[0]):
    if not (0 <= command[i] <= last_command and -1.0 <= power[i] <= 1.0 and -1.0 <= direction[i] <= 1.0
            and -1.0 <= neck[i] <= 1.0):
      return False
  return True


@kernel
def _judge(pos, heading, neck, headings, necks, keepers, half, radius, taken_cycles, counter):
  """Keeps the headings and necks for the next episode's start; returns the referee's call."""
  headings[:] = heading
  necks[:] = neck
  return coach.judge(pos, keepers, half, radius, taken_cycles, counter)


class Keepaway(control.Task):
  """K keepers hold the ball in a square region against T takers, under the server's rules.

  Action: a dict of (players,) arrays, keepers first, then takers (see `parse_action`):
    command    ints: 0 none, 1 dash, 2 turn, 3 kick; one body command a cycle.
    power      in [-1, 1]: dash or kick power ×100; a negative dash runs backward, a
               negative kick kicks opposite to `direction`.
    direction  in [-1, 1], ×180°: the turn moment, or the kick direction off the body.
    neck       in [-1, 1], ×180°: the turn_neck moment, with any body command.
  Rewards are one value per player: −1 for keepers and +1 for takers on the step that
  ends an episode by "taken" or "out", 0 otherwise (a time-limit end is a truncation,
  not a loss, so it pays 0).
  """

  def __init__(self, keepers, takers, region, vision, noise, seed, time_limit):
    self.config = dict(keepers=keepers, takers=takers, region=float(region), vision=vision,
                       noise=noise, seed=seed,
                       time_limit=None if math.isinf(time_limit) else float(time_limit))
    self.keepers, self.takers = keepers, takers
    self.players = keepers + takers
    self.noise = noise
    self.random = np.random.default_rng(seed)
    self.start = CornerStart(keepers, takers, region)
    self.referee = Referee(keepers, region)
    # The server's see timing as our harness's players get it (message logs, 4 runs of 4):
    # the keepers' see clocks put half their sees after their think, the takers' none, and
    # each team's players share one clock.
    self._vision = VISIONS[vision](self.players, late=np.arange(self.players) < keepers)
    cycles = time_limit / params.TIMING.cycle_s
    self.time_limit_cycles = math.inf if math.isinf(cycles) else max(1, round(cycles))
    self.cycle = 0
    self.end_reason = None
    self._observation = None
    # dm_control resets qpos to the model's at every reset; these carry the players'
    # headings and necks over, as the server does.  Before the first episode keepers
    # face +x and takers −x, as the server sets the two sides up.
    self._headings = np.r_[np.zeros(keepers), np.full(takers, np.pi)]
    self._necks = np.zeros(self.players)
    self._noise = np.empty(3 * self.players + 2)      # each cycle's draws; the kernel reads them
    r = self.referee
    # `_judge`'s arguments after the state, gathered once: this runs every cycle.
    self._judging = (self._headings, self._necks, r.keepers, r.half, r.radius, r.taken_cycles,
                     r.counter)

  def initialize_episode(self, physics):
    """The coach's reset: players in their corners, the ball at rest 4 m in from (−,−).

    Headings and necks carry over from the last episode, as in the server.
    """
    positions = self.start(self.random)
    physics.set_positions(positions)
    physics.set_velocities(np.zeros_like(positions))
    physics.set_headings(self._headings)
    physics.set_necks(self._necks)
    self.referee.reset()
    self.cycle = 0
    self.end_reason = None
    pos, vel, heading, neck = physics.state()
    physics.kicks[:] = 0.0
    self._vision.kicks = physics.kicks          # the observation copies them every cycle
    self._observation = self._vision.reset(self.random, pos, vel, heading, neck)

  def state(self) -> dict:
    """What carries over from one episode to the next, for a checkpoint: the random
    stream's state, the players' headings and necks, and what the vision keeps of the
    episode's end (`vision_old`, with quantised or limited vision after an episode; copies)."""
    return {"random": self.random.bit_generator.state, "headings": self._headings.copy(),
            "necks": self._necks.copy(), **self._vision.state()}

  def load_state(self, state: dict) -> None:
    """Restores what `state` returned; ValueError or TypeError if it is not this task's."""
    headings, necks = np.asarray(state["headings"]), np.asarray(state["necks"])
    if headings.shape != self._headings.shape or necks.shape != self._necks.shape:
      raise ValueError(f"the state is of {headings.size} players' headings and {necks.size} "
                       f"necks; this task has {self.players} players")
    self._vision.load_state(state)          # checked first: it raises on a bad shape
    self.random.bit_generator.state = state["random"]
    self._headings[:], self._necks[:] = headings, necks

  def _name(self, player: int) -> str:
    return f"keeper_{player}" if player < self.keepers else f"taker_{player - self.keepers}"

  def parse_action(self, action):
    """Returns the checked (command, power, direction, neck) arrays, or raises ValueError.

    The arrays are contiguous, writable int64 and float64, whatever the caller gave
    (read-only, strided, int32, float32): the kernels then never meet a new array type,
    so numba never compiles during play.  The error names the player and the field;
    nothing is changed before the check.
    """
    if type(action) is dict and len(action) == 4:
      # The usual case, checked in one kernel call: exact types and shapes, all in range.
      # Anything else, valid or not, takes the full check below, which names the fault.
      c, p = action.get("command"), action.get("power")
      d, n = action.get("direction"), action.get("neck")
      if (type(c) is np.ndarray and type(p) is np.ndarray and type(d) is np.ndarray
          and type(n) is np.ndarray and c.dtype is _INT and p.dtype is _FLOAT
          and d.dtype is _FLOAT and n.dtype is _FLOAT and c.shape == p.shape == d.shape
          == n.shape == (self.players,) and c.flags.carray and p.flags.carray
          and d.flags.carray and n.flags.carray and _all_valid(c, p, d, n, LAST_COMMAND)):
        return [c, p, d, n]
    if not isinstance(action, Mapping):
      raise ValueError(f"an action must be a dict with keys {list(ACTION_FIELDS)}, one (players,) "
                       f"array each; got {type(action).__name__}")
    if len(action) != 4 or any(k not in action for k in ACTION_FIELDS):
      unknown = sorted(map(str, set(action) - set(ACTION_FIELDS)))
      missing = [k for k in ACTION_FIELDS if k not in action]
      raise ValueError(f"action keys must be {list(ACTION_FIELDS)}; "
                       + (f"missing {missing}" if missing else "")
                       + ("; " if missing and unknown else "")
                       + (f"unknown {unknown}" if unknown else ""))
    given = [self._field_array(action, key) for key in ACTION_FIELDS]
    # "CAW": the layout the kernels were compiled for (C-contiguous, aligned, writable).
    arrays = [np.require(a, _INT if key == "command" else _FLOAT, "CAW")
              for key, a in zip(ACTION_FIELDS, given)]
    if _all_valid(*arrays, LAST_COMMAND):
      return arrays
    for key, a, original in zip(ACTION_FIELDS, arrays, given):
      bad = _first_bad(a, 0, LAST_COMMAND) if key == "command" else _first_bad(a, -1.0, 1.0)
      if bad < 0:
        continue
      value = original[bad].item()      # as given: a uint64 2**63 is negative once int64
      if key == "command":
        raise ValueError(f"action['command'][{bad}] ({self._name(bad)}) must be "
                         f"{_COMMAND_NAMES}, got {value!r}")
      what = "finite" if not np.isfinite(a[bad]) else "in [-1, 1]"
      raise ValueError(f"action[{key!r}][{bad}] ({self._name(bad)}) must be {what}, "
                       f"got {value!r}")
    return arrays      # not reached: _all_valid and _first_bad test the same ranges

  def _field_array(self, action, key: str) -> np.ndarray:
    """`action[key]` as an array of the right shape and kind (not yet converted), or ValueError."""
    value = action[key]
    if isinstance(value, np.ma.MaskedArray):
      raise ValueError(f"action[{key!r}] is a masked array, whose mask would be ignored; pass "
                       "a plain array (value.filled(...))")
    try:
      a = np.asarray(value)
    except Exception as e:      # ragged lists and the like
      raise ValueError(f"action[{key!r}] is not an array: {e}") from None
    if a.shape != (self.players,):
      raise ValueError(f"action[{key!r}] must have shape ({self.players},): one entry per "
                       f"player, keepers first, then takers; got shape {a.shape}")
    if key == "command" and a.dtype.kind not in "iu":
      raise ValueError(f"action['command'] must hold integers {_COMMAND_NAMES}; got dtype "
                       f"{a.dtype}")
    if key != "command" and a.dtype.kind not in "iuf":
      raise ValueError(f"action[{key!r}] must hold real numbers in [-1, 1]; got dtype {a.dtype}")
    return a

  def before_step(self, action, physics):
    """Applies the players' commands, the speed caps and the movement and turn noise."""
    command, power, direction, neck = self.parse_action(action)   # before any draw
    noise = self.random.random(out=self._noise) if self.noise else _NO_NOISE
    physics.apply_commands(command, power, direction, neck, noise)

  def after_step(self, physics):
    """Runs the referee and the players' vision on the moved, collided state, as the
    physics' step left it in its `state_buffers`."""
    self.cycle += 1
    pos, vel, heading, neck = physics.state_buffers
    ended = _judge(pos, heading, neck, *self._judging)
    self.end_reason = coach.END_REASONS[ended]
    if not ended and self.cycle >= self.time_limit_cycles:
      self.end_reason = "time"
    if self.end_reason is not None:
      self._vision.episode_ends()     # what a late see at the next reset shows
    self._observation = self._vision.observe(self.cycle, pos, vel, heading, neck)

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
    n = self.players
    return collections.OrderedDict([
        ("command", specs.BoundedArray((n,), np.int64, 0, LAST_COMMAND, name="command")),
        ("power", specs.BoundedArray((n,), np.float64, -1.0, 1.0, name="power")),
        ("direction", specs.BoundedArray((n,), np.float64, -1.0, 1.0, name="direction")),
        ("neck", specs.BoundedArray((n,), np.float64, -1.0, 1.0, name="neck")),
    ])

  def observation_spec(self, physics):
    return observation_spec(self.players)

  def reward_spec(self):
    return specs.Array((self.players,), np.float64, name="reward")


def no_op(players: int) -> dict:
  """An action in which nobody does anything."""
  return {"command": np.zeros(players, np.int64), "power": np.zeros(players),
          "direction": np.zeros(players), "neck": np.zeros(players)}


class Environment(control.Environment):
  """`control.Environment` with a per-player reward spec and actions always checked.

  The time limit is the task's (`get_termination`); `load` builds this with dm_control's
  own step limit off (`time_limit=math.inf`), so no step counter is kept.
  """

  def reset(self):
    """`control.Environment.reset` with one forward pass, not two: the one it makes before
    the coach places everyone is recomputed by the one after."""
    self._reset_next_step = False
    physics = self._physics
    mujoco.mj_resetData(physics.model.ptr, physics.data.ptr)
    self._task.initialize_episode(physics)
    physics.after_reset()
    observation = self._task.get_observation(physics)
    if self._flat_observation:
      observation = control.flatten_observation(observation)
    return dm_env.TimeStep(dm_env.StepType.FIRST, None, None, observation)

  def step(self, action):
    """`control.Environment.step`, in one call: this runs every cycle."""
    task, physics = self._task, self._physics
    if self._reset_next_step:
      # The action is ignored on a resetting step, but a malformed one is still an error.
      task.parse_action(action)
      return self.reset()
    task.before_step(action, physics)
    physics.step(self._n_sub_steps)
    task.after_step(physics)
    reward = task.get_reward(physics)
    observation = task.get_observation(physics)
    if self._flat_observation:
      observation = control.flatten_observation(observation)
    discount = task.get_termination(physics)
    if discount is not None:
      self._reset_next_step = True
      return dm_env.TimeStep(dm_env.StepType.LAST, reward, discount, observation)
    return dm_env.TimeStep(dm_env.StepType.MID, reward, 1.0, observation)

  def reward_spec(self):
    return self._task.reward_spec()


def _check_config(config) -> None:
  """Raises ValueError naming the first bad override."""
  field.check_size(config["keepers"], config["takers"], config["region"])
  if not isinstance(config["vision"], str) or config["vision"] not in VISIONS:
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


def load(name: str = "keepaway_3v2", **overrides: int | float | str | bool | None) -> Environment:
  """Returns the named keepaway task as a `dm_env.Environment`.

  Args:
    name: one of `TASKS`.
    **overrides: any of keepers, takers, region (m), vision ("full", "limited" or
      "quantised"),
      noise (bool), seed (int or None), time_limit (s, default unlimited; None is
      unlimited too, as `task.config` and the results' JSON hold it).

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
  if config["time_limit"] is None:      # read back from a config.json
    config["time_limit"] = math.inf
  _check_config(config)
  config["keepers"], config["takers"] = int(config["keepers"]), int(config["takers"])
  config["noise"] = bool(config["noise"])
  config["region"] = float(config["region"])
  config["time_limit"] = float(config["time_limit"])
  if config["seed"] is not None:
    config["seed"] = int(config["seed"])
  physics = Physics.from_xml_string(
      field.build(config["keepers"], config["takers"], float(config["region"])))
  task = Keepaway(**config)
  return Environment(physics, task, time_limit=math.inf, n_sub_steps=1, legacy_step=False)
