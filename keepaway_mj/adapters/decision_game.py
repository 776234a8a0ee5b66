"""The episode loop seen as decisions: what the decision-level adapters share.

A `DecisionGame` holds a keepaway task, the team with no decision policy and the runner,
and plays the runner's episode up to each decision step, where its caller answers.
"""

import dataclasses

import gymnasium
import numpy as np

from keepaway_mj.decisions import state_variables
from keepaway_mj.play.game import Game
from keepaway_mj.play.runner import Runner
from keepaway_mj.skills import DECIDE

# Episodes in a row that may end before their first decision (the ball out untouched)
# before a start gives up: with noise a few may, but a hundred means no forward can ever
# reach the ball, say under a time limit of a cycle or two.
MAX_EMPTY_EPISODES = 100



class DecisionGame:
  """Keepaway at the decision level: the runner's episode, paused at each decision step.

  Args:
    game: the task's settings and the takers' strategy (`keepaway_mj.play.game.Game`).
  """

  def __init__(self, game: Game):
    self.env = game.task()
    task = self.env.task            # its settings checked, and in Python types
    self.keepers, self.takers = task.keepers, task.takers
    self.game = dataclasses.replace(game, keepers=task.keepers, takers=task.takers,
                                    region=task.config["region"], noise=task.noise,
                                    time_limit=float(game.time_limit))
    self.team = self.game.team(policy=None)
    self.runner = Runner(self.env, self.team)
    self.names = tuple(state_variables.names(self.keepers, self.takers))
    high = np.full(len(self.names), 2.0 * self.game.region)
    high[state_variables.Layout(self.keepers, self.takers).mate_angle] = 180.0
    self.space = gymnasium.spaces.Box(0.0, high, (len(self.names),), np.float64)
    self._game = None
    self.end = None

  def __getstate__(self):
    if self._game is not None:
      raise TypeError("a decision-level keepaway env can be copied (pickled) only between "
                      "episodes: before reset() or after an episode's end")
    return self.__dict__

  def reseed(self, seed: int) -> None:
    """A fresh task with this seed and a team that forgets everything, not just a fresh
    random stream: the coach carries the players' headings over from the last episode, and
    the players their own beliefs and last words, so only a fresh start repeats an episode."""
    self.env = self.game.task(seed)
    self.team.forget()
    self.runner = Runner(self.env, self.team)

  def start(self):
    """Plays a new episode to its first decision: (forward, state, cycle, skipped), where
    `skipped` lists (cycles, reason) of the episodes that ended before any decision."""
    skipped = []
    for _ in range(MAX_EMPTY_EPISODES):
      self._game, self.end = self.runner.play(), None
      try:
        forward, state, cycle = next(self._game)
        return forward, self.clip(state), cycle, tuple(skipped)
      except StopIteration as stop:
        skipped.append((stop.value.cycles, stop.value.reason))
    self._game = None
    raise ValueError(
        f"{MAX_EMPTY_EPISODES} episodes in a row ended before any forward's first decision "
        f"(time_limit={self.game.time_limit:g} s, region={self.game.region:g} m): "
        "no forward can reach the ball; give the episodes more time")

  @property
  def playing(self) -> bool:
    return self._game is not None

  def send(self, action: int):
    """Carries out the pending decision; returns the next (forward, state, cycle), or None
    at the episode's end (then `end` holds the runner's `EpisodeEnd`)."""
    try:
      forward, state, cycle = self._game.send(int(action))
    except StopIteration as stop:
      self._game, self.end = None, stop.value
      # The final observation into every belief; the commands it plans are never sent.
      self.team.plan(self.runner.step.observation)
      return None
    return forward, self.clip(state), cycle

  def deciding(self) -> list[int]:
    """The forwards at a decision step this cycle, in the order the runner asks them
    (read at the cycle's first decision, before any is carried out)."""
    return [i for i in range(self.keepers) if self.team.modes[i] == DECIDE]

  def state_of(self, forward: int) -> np.ndarray:
    """Forward's state variables now, from its own beliefs, with itself as K1."""
    state, _ = state_variables.state_variables(self.team.world.position[forward], forward + 1,
                                               self.keepers)
    return self.clip(state)

  def clip(self, state) -> np.ndarray:
    return np.clip(state, self.space.low, self.space.high)

  @property
  def cycle(self) -> int:
    return self.env.task.cycle

