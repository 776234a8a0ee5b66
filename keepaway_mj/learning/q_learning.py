"""The paper's Q-learning (Section 6), each forward on its own, in the SMDP of decision steps.

Per forward, with counter = cycles since its last decision:

  when the ball is kickable for it (a decision step):
      if it owes an update: UpdateRL(0) with its own state;
      LastAction = argmax_a Q(a, state) (ε-greedy), LastVariables = state;
  when the ball becomes kickable for another forward (that forward decides):
      if it owes an update: UpdateRL(0) with the other forward's state and action values;
  at the episode's end: if it owes an update, UpdateRL(−1);

  UpdateRL(r): TdError = r·γ^(counter−1) + γ^counter·max_a Q(a, s′) − Q(LastAction, LastVariables)

with no bootstrap term at the end of the episode.

Two counters.  `counter="cycles"` (the default) counts every cycle since the
decision, so the value of a state approximates −γ^(cycles to the end − 1), the return
of Section 5.  `counter="paper"` is the paper's pseudo-code as written: the counter
grows only in cycles in which no forward can kick the ball, an update is made only
when it is above 0, and a forward's counter stops (−1) once another forward has the
ball.  Consecutive Hold decisions then get no update, and holding is never
discounted.
"""

import numpy as np

from keepaway_mj.learning.base import LEARNERS, TileLearner


COUNTERS = ("cycles", "paper")


@LEARNERS.add("q", label="Q-learning (the paper's)")
class QLearner(TileLearner):
  """Per-forward SMDP Q-learning with hashed tile coding (the paper's algorithm)."""

  def __init__(self, keepers, coder, alpha=0.125, gamma=0.99, epsilon=0.0, seed=None, learn=True,
               counter="cycles"):
    super().__init__(keepers, coder, alpha, gamma, epsilon, seed, learn)
    if counter not in COUNTERS:
      raise ValueError(f"counter must be one of {COUNTERS}, got {counter!r}")
    self.counter_kind = counter
    self.wants_cycles = counter == "paper"
    self.counter = np.full(keepers, -1, np.int64)     # the paper's counter
    self.td_errors = []      # kept only when `trace` is set, for tests and inspection
    self.trace = False

  def on_cycle(self, forward_has_ball: bool) -> None:
    """The paper's counter grows in every cycle in which no forward can kick the ball."""
    if not forward_has_ball:
      self.counter[self.counter >= 0] += 1

  def _counter(self, forward: int, cycle: int) -> int:
    if self.counter_kind == "paper":
      return int(self.counter[forward])
    return cycle - self.last_cycle[forward]

  def _update_rl(self, forward: int, reward: float, cycle: int, next_q=None) -> None:
    counter = self._counter(forward, cycle)
    target = reward * self.gamma ** (counter - 1)
    if next_q is not None:
      target += self.gamma ** counter * next_q.max()
    td_error = target - self.q(forward, self.last_tiles[forward])[self.last_action[forward]]
    if self.trace:
      self.td_errors.append((forward, float(td_error)))
    self.adjust(forward, td_error)
    self.pending[forward] = False

  def decide(self, state, forward, cycle):
    tiles = self.coder.tiles(state)
    if self.learn:
      for f in range(self.keepers):
        if self.pending[f] and self._counter(f, cycle) > 0:
          # The forward's own next decision, or the ball reaching another forward.
          self._update_rl(f, 0.0, cycle, self.q(f, tiles))
        if f != forward:
          self.pending[f] = False
          self.counter[f] = -1
    action = self.choose(self.q(forward, tiles))
    self.remember(forward, action, tiles, cycle)
    self.counter[forward] = 0
    return action

  def end_episode(self, cycle):
    if self.learn:
      for f in range(self.keepers):
        if self.pending[f] and self._counter(f, cycle) > 0:
          self._update_rl(f, -1.0, cycle)
      self.pending[:] = False
      self.counter[:] = -1
