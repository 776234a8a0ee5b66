"""SMDP Sarsa(λ), as in the 2005 keepaway framework.

Each forward learns only from its own decisions.  The reward of a decision is the
number of cycles until the forward's next decision (or the episode's end), so with
γ = 1 the return is the time the keepers keep the ball.  Eligibility traces are
replacing and decay by (γλ)^cycles; with λ = 0 (the framework's value) this is
one-step SMDP Sarsa.
"""

import numpy as np

from keepaway_mj.learning.base import LEARNERS, TileLearner
from keepaway_mj.tilecoding import update

MIN_TRACE = 0.01


@LEARNERS.add("sarsa", label="SMDP Sarsa(λ) (the 2005 framework's)")
class SarsaLearner(TileLearner):
  """Per-forward SMDP Sarsa(λ) with hashed tile coding."""

  def __init__(self, keepers, coder, alpha=0.125, gamma=1.0, epsilon=0.01, lam=0.0, seed=None,
               learn=True):
    super().__init__(keepers, coder, alpha, gamma, epsilon, seed, learn)
    if not 0.0 <= lam <= 1.0:
      raise ValueError(f"lambda must be in [0, 1], got {lam!r}")
    self.lam = float(lam)
    self.traces = [[] for _ in range(keepers)]   # per forward: [action, tiles, trace]

  def _apply(self, forward: int, td_error: float, decay: float) -> None:
    """Updates the last decision and, with λ > 0, the earlier ones in its trace."""
    self.adjust(forward, td_error)
    kept = []
    for entry in self.traces[forward]:
      update(self.weights[forward, entry[0]], entry[1], self.step_size * td_error * entry[2])
      entry[2] *= decay
      if entry[2] >= MIN_TRACE:
        kept.append(entry)
    self.traces[forward] = kept

  def _learn(self, forward: int, cycle: int, next_value) -> None:
    elapsed = cycle - self.last_cycle[forward]
    previous = self.q(forward, self.last_tiles[forward])[self.last_action[forward]]
    td_error = elapsed + (0.0 if next_value is None else self.gamma ** elapsed * next_value) - previous
    decay = (self.gamma * self.lam) ** elapsed
    if self.lam > 0:
      # The decision just updated joins the trace for later updates (replacing traces).
      self.traces[forward] = [e for e in self.traces[forward]
                              if not np.array_equal(e[1], self.last_tiles[forward])]
    self._apply(forward, td_error, decay)
    if self.lam > 0 and next_value is not None and decay >= MIN_TRACE:
      self.traces[forward].append([int(self.last_action[forward]),
                                   self.last_tiles[forward].copy(), decay])
    self.pending[forward] = False

  def decide(self, state, forward, cycle):
    tiles = self.coder.tiles(state)
    q = self.q(forward, tiles)
    action = self.choose(q)
    if self.learn and self.pending[forward]:
      self._learn(forward, cycle, q[action])
    self.remember(forward, action, tiles, cycle)
    return action

  def end_episode(self, cycle):
    if self.learn:
      for f in range(self.keepers):
        if self.pending[f]:
          self._learn(f, cycle, None)
        self.traces[f] = []
