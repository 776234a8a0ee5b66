"""Simulated passes and their outcomes: the training data of the pass evaluator.

A pass succeeds when a keeper other than the passer is the next player with the
ball kickable (true state, as the coach sees it); it fails when a taker is, when
the episode ends first, or when the ball comes back to the passer after leaving it.
"""

import numpy as np

from keepaway_mj import params, seeding
from keepaway_mj.decisions import pass_evaluation, policies, state_variables
from keepaway_mj.play.game import Game
from keepaway_mj.play.runner import Recorder, Runner


class PassOutcomes(Recorder):
  """Collects (features, succeeded) for every pass."""

  def __init__(self, keepers: int, takers: int):
    self.keepers = keepers
    self.layout = state_variables.Layout(keepers, takers)
    self.features, self.outcomes = [], []
    self._pending = None          # (passer, features, ball has left the passer)

  def _resolve(self, succeeded: bool) -> None:
    self.features.append(self._pending[1])
    self.outcomes.append(succeeded)
    self._pending = None

  def on_decision(self, runner, decision):
    if self._pending is not None:
      self._resolve(False)        # the passer has the ball back
    if decision.action > 0:
      x = pass_evaluation.features(decision.state, decision.action - 1, self.layout)
      self._pending = [decision.forward, x, False]

  def on_cycle(self, runner):
    if self._pending is None:
      return
    pos = runner.env.physics.positions()
    near = np.sum((pos[1:] - pos[0]) ** 2, axis=1) <= params.KICKABLE_RADIUS ** 2
    passer = self._pending[0]
    if near[self.keepers:].any():
      self._resolve(False)
    elif np.delete(near[:self.keepers], passer).any():
      self._resolve(True)
    elif not near[passer]:
      self._pending[2] = True
    elif self._pending[2]:
      self._resolve(False)

  def on_episode_end(self, runner, end):
    if self._pending is not None:
      self._resolve(False)


def collect(episodes: int, seed: int, progress=None, game: Game = Game()):
  """Plays the Random policy for `episodes` episodes; returns (features, outcomes) arrays."""
  env = game.task(seed)
  keepers, takers = game.keepers, game.takers
  team = game.team(policies.Random(keepers, takers, seed=seeding.derive(seed, "policy")))
  outcomes = PassOutcomes(keepers, takers)
  Runner(env, team, [outcomes]).run(episodes, progress)
  return np.array(outcomes.features), np.array(outcomes.outcomes, float)
