"""The paper's decision problem (the SMDP of decision steps) as a gymnasium environment.

Each `step` carries out one decision of the forward with the ball; the other players,
and the other forwards' moves, are played by the skills until the next decision step of
any forward or the episode's end.  The runner's episode loop does the playing: this
adapter only answers its decision requests.

Observation: the deciding forward's 4K + 2T − 3 state variables (distances in metres,
then angles in degrees), clipped to [0, 2·region] for distances and [0, 180] for angles;
`observation_names` names them in order ("dist(K1,C)", "dist(K1,K2)", ...).  At the
episode's end it is the last deciding forward's, from its view of the final state.
Action: Discrete(K): 0 = HoldBall, k = PassBall to the k-th nearest teammate.
Reward: the simulated seconds until the next decision or the end, so an episode's
rewards add up to its duration after the first decision.
Ending: terminated when the ball is taken or out, truncated at the time limit.
Info: `forward` (int: the deciding forward, at the end the last one that decided),
`cycles` (int, since the episode began) and `end_reason` (str: "" during play, then
"taken", "out" or "time").  Each key keeps its type, as vector envs need.
The takers play `takers_strategy` (a name in `keepaway_mj.skills.taker.TAKERS`).
Rendering: render_mode="rgb_array" gives the field through the overhead camera
(needs MUJOCO_GL=egl or osmesa; see `keepaway_mj.views.frames`).
"""

import dataclasses
import numbers

import gymnasium
import numpy as np

from keepaway_mj import params
from keepaway_mj.decisions import state_variables
from keepaway_mj.play.game import Game
from keepaway_mj.play.runner import Runner
from keepaway_mj.views import frames

# Episodes in a row that may end before their first decision (the ball out untouched)
# before reset gives up: with noise a few may, but a hundred means no forward can ever
# reach the ball, say under a time limit of a cycle or two.
MAX_EMPTY_EPISODES = 100


class KeepawayEnv(gymnasium.Env):
  """Keepaway at the paper's decision level."""

  metadata = {"render_modes": ["rgb_array"], "render_fps": frames.FPS}

  def __init__(self, keepers: int = Game.keepers, takers: int = Game.takers,
               region: float = Game.region, vision: str = Game.vision, noise: bool = Game.noise,
               time_limit: float = Game.time_limit, render_mode=None,
               takers_strategy: str = Game.takers_strategy):
    if render_mode is not None and render_mode not in self.metadata["render_modes"]:
      raise ValueError(f"render_mode must be None or one of {self.metadata['render_modes']}, "
                       f"got {render_mode!r} (for a recording of many episodes see `python "
                       "train.py replay`)")
    self.render_mode = render_mode
    game = Game(keepers, takers, region, vision, noise, time_limit, takers_strategy)
    self._env = game.task()
    task = self._env.task            # its settings checked, and in Python types
    keepers, takers, region = task.keepers, task.takers, task.config["region"]
    self.game = dataclasses.replace(game, keepers=keepers, takers=takers, region=region,
                                    noise=task.noise, time_limit=float(time_limit))
    self.keepers = keepers
    self.team = self.game.team(policy=None)
    self.runner = Runner(self._env, self.team)
    self.observation_names = tuple(state_variables.names(keepers, takers))
    n = len(self.observation_names)
    layout = state_variables.Layout(keepers, takers)
    high = np.full(n, 2.0 * region)
    high[layout.mate_angle] = 180.0
    self._high = high
    self.observation_space = gymnasium.spaces.Box(0.0, high, (n,), np.float64)
    self.action_space = gymnasium.spaces.Discrete(keepers)
    self._game = None
    self._camera = frames.FieldCamera()

  def _observe(self, state) -> np.ndarray:
    return np.clip(state, 0.0, self._high)

  def _final_observation(self) -> np.ndarray:
    """The last deciding forward's state variables, from its beliefs after the final cycle."""
    team = self.team
    # Updates the beliefs with the final observation; the commands it plans are never sent.
    team.plan(self.runner.step.observation)
    state, _ = state_variables.state_variables(team.world.position[self._forward],
                                               self._forward + 1, self.keepers)
    return self._observe(state)

  def reset(self, *, seed=None, options=None):
    if seed is not None:
      if isinstance(seed, (bool, np.bool_)) or not isinstance(seed, numbers.Integral):
        raise ValueError(f"seed must be a non-negative integer or None, got {seed!r}")
      # A fresh task, not just a fresh random stream: the coach carries the players'
      # headings over from the last episode, so only a new task repeats an episode.
      self._env = self.game.task(seed)
      self.runner = Runner(self._env, self.team)
      seed = int(seed)
    super().reset(seed=seed)
    for _ in range(MAX_EMPTY_EPISODES):
      self._game = self.runner.play()
      try:
        forward, state, cycle = next(self._game)
        break
      except StopIteration:
        continue      # the ball went out before any forward touched it: a new episode
    else:
      self._game = None
      raise ValueError(
          f"{MAX_EMPTY_EPISODES} episodes in a row ended before any forward's first decision "
          f"(time_limit={self.game.time_limit:g} s, region={self.game.region:g} m): "
          "no forward can reach the ball; give the episodes more time")
    self._forward, self._cycle, self._obs = forward, cycle, self._observe(state)
    return self._obs, {"forward": forward, "cycles": cycle, "end_reason": ""}

  def step(self, action):
    if self._game is None:
      raise RuntimeError("call reset() before step()")
    if isinstance(action, (bool, np.bool_)) or not (
        isinstance(action, (int, np.integer)) or (type(action) is np.ndarray    # not masked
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
      cycle = self._env.task.cycle
      reward = (cycle - self._cycle) * params.TIMING.cycle_s
      info = {"forward": self._forward, "cycles": cycle, "end_reason": end.reason}
      return (self._final_observation(), reward, end.reason != "time", end.reason == "time",
              info)
    reward = (cycle - self._cycle) * params.TIMING.cycle_s
    self._forward, self._cycle, self._obs = forward, cycle, self._observe(state)
    return self._obs, reward, False, False, {"forward": forward, "cycles": cycle, "end_reason": ""}

  def render(self):
    """The field now, as an (H, W, 3) uint8 frame, for render_mode="rgb_array"."""
    if self.render_mode is None:
      gymnasium.logger.warn("render() without a render_mode: make the env with "
                            "render_mode=\"rgb_array\"")
      return None
    return self._camera(self._env.physics)

  def close(self):
    self._camera.close()
