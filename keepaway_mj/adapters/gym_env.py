"""The paper's decision problem (the SMDP of decision steps) as a gymnasium environment.

Each `step` carries out one decision of the forward with the ball; the other players,
and the other forwards' moves, are played by the skills until the next decision step of
any forward or the episode's end.  The runner's episode loop does the playing: this
adapter only answers its decision requests.

Observation: the deciding forward's 4K + 2T − 3 state variables (distances in metres,
then angles in degrees), clipped to [0, 2·region] for distances and [0, 180] for angles.
Action: Discrete(K): 0 = HoldBall, k = PassBall to the k-th nearest teammate.
Reward: the simulated seconds until the next decision or the end, so an episode's
rewards add up to its duration after the first decision.
Ending: terminated when the ball is taken or out, truncated at the time limit.
Info: `forward`, `cycles` (since the episode began) and `end_reason`.
"""

import math

import gymnasium
import numpy as np

from keepaway_mj import params, tasks
from keepaway_mj.decisions import state_variables
from keepaway_mj.decisions.policy_space import Team
from keepaway_mj.experiments.runner import Runner


class KeepawayEnv(gymnasium.Env):
  """Keepaway at the paper's decision level."""

  metadata = {"render_modes": []}

  def __init__(self, keepers: int = 3, takers: int = 2, region: float = params.COACH.region,
               vision: str = "full", noise: bool = True, time_limit: float = math.inf,
               render_mode=None):
    if render_mode is not None:
      raise ValueError(f"KeepawayEnv does not render; got render_mode={render_mode!r} "
                       "(record a replay with `python train.py replay` instead)")
    self._config = dict(keepers=keepers, takers=takers, region=region, vision=vision,
                        noise=noise, time_limit=time_limit)
    self._env = tasks.load(**self._config, seed=None)
    self.keepers = keepers
    self.team = Team(keepers, takers, float(region), policy=None)
    self.runner = Runner(self._env, self.team)
    n = state_variables.count(keepers, takers)
    layout = state_variables.Layout(keepers, takers)
    high = np.full(n, 2.0 * region)
    high[layout.mate_angle] = 180.0
    self._high = high
    self.observation_space = gymnasium.spaces.Box(0.0, high, (n,), np.float64)
    self.action_space = gymnasium.spaces.Discrete(keepers)
    self._game = None

  def _observe(self, state) -> np.ndarray:
    return np.clip(state, 0.0, self._high)

  def reset(self, *, seed=None, options=None):
    super().reset(seed=seed)
    if seed is not None:
      # A fresh task, not just a fresh random stream: the coach carries the players'
      # headings over from the last episode, so only a new task repeats an episode.
      self._env = tasks.load(**self._config, seed=seed)
      self.runner = Runner(self._env, self.team)
    while True:
      self._game = self.runner.play()
      try:
        forward, state, cycle = next(self._game)
        break
      except StopIteration:
        continue      # the ball went out before any forward touched it: a new episode
    self._cycle, self._obs = cycle, self._observe(state)
    return self._obs, {"forward": forward, "cycles": cycle, "end_reason": None}

  def step(self, action):
    if self._game is None:
      raise RuntimeError("call reset() before step()")
    if isinstance(action, (bool, np.bool_)) or not (
        isinstance(action, (int, np.integer)) or (isinstance(action, np.ndarray)
                                                  and action.shape == ()
                                                  and np.issubdtype(action.dtype, np.integer))):
      raise ValueError(f"action must be an integer in [0, {self.keepers - 1}], got {action!r} "
                       f"of type {type(action).__name__}")
    if not self.action_space.contains(int(action)):
      raise ValueError(f"action must be in [0, {self.keepers - 1}] (0 = hold, k = pass to the "
                       f"k-th nearest teammate), got {int(action)}")
    try:
      forward, state, cycle = self._game.send(int(action))
    except StopIteration as stop:
      end = stop.value
      self._game = None
      reward = (self._env.task.cycle - self._cycle) * params.TIMING.cycle_s
      info = {"forward": None, "cycles": self._env.task.cycle, "end_reason": end.reason}
      return self._obs, reward, end.reason != "time", end.reason == "time", info
    reward = (cycle - self._cycle) * params.TIMING.cycle_s
    self._cycle, self._obs = cycle, self._observe(state)
    return self._obs, reward, False, False, {"forward": forward, "cycles": cycle, "end_reason": None}
