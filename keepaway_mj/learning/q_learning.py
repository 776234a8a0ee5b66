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

from keepaway_mj.kernels import kernel
from keepaway_mj.learning.base import LEARNERS, TileLearner
from keepaway_mj.tilecoding import update, values

COUNTERS = ("cycles", "paper")


@kernel
def _update_rl(weights, tiles, action, reward, counter, powers, step_size, next_q):
  """UpdateRL(reward) of one forward's (action, tiles); `next_q` empty at the end.  Returns δ."""
  target = reward * powers[counter - 1]
  if next_q.shape[0] > 0:
    target += powers[counter] * next_q.max()
  td_error = target - values(weights[action:action + 1], tiles)[0]     # that action's alone
  update(weights[action], tiles, step_size * td_error)
  return td_error


@kernel
def _owed_updates(weights, tiles, forward, cycle, paper, powers, step_size, decisions, counter,
                  updated, td_errors, q_out):
  """Every update owed when `forward` decides at `tiles`, UpdateRL(0), or with forward −1
  when the episode ends, UpdateRL(−1); then every other forward's counter stops.
  `decisions` is the learner's record of each forward's last decision (`TileLearner`).

  Marks in `updated` who was updated, with δ in `td_errors`, and returns 0; or, changing
  nothing, returns how many `powers` (γ^0, γ^1, ...) it needs if it has fewer.  Then
  `q_out` holds the deciding forward's action values at `tiles`, after its update.
  """
  last = decisions[0]
  pending, last_cycle = last.pending, last.last_cycle
  need = 0
  for f in range(weights.shape[0]):
    n = counter[f] if paper else cycle - last_cycle[f]
    if pending[f] and n >= powers.shape[0]:
      need = max(need, n + 1)
  if need > 0:
    return need
  end = forward < 0
  for f in range(weights.shape[0]):
    updated[f] = False
    n = counter[f] if paper else cycle - last_cycle[f]
    if pending[f] and n > 0:
      # The forward's own next decision, the ball reaching another forward, or the end.
      next_q = np.empty(0) if end else values(weights[f], tiles)
      td_errors[f] = _update_rl(weights[f], last.last_tiles[f], last.last_action[f],
                                -1.0 if end else 0.0, n, powers, step_size, next_q)
      updated[f] = True
      pending[f] = False
    if f != forward:
      pending[f] = False
      counter[f] = -1
  if not end:
    q_out[:] = values(weights[forward], tiles)
  return 0


@LEARNERS.add("q", label="Q-learning (the paper's)")
class QLearner(TileLearner):
  """Per-forward SMDP Q-learning with hashed tile coding (the paper's algorithm)."""

  def __init__(self, keepers, coder, alpha=0.125, gamma=0.99, epsilon=0.0, seed=None, learn=True,
               counter="cycles"):
    super().__init__(keepers, coder, alpha, gamma, epsilon, seed, learn)
    if counter not in COUNTERS:
      raise ValueError(f"counter must be one of {COUNTERS}, got {counter!r}")
    self._paper = counter == "paper"
    self.wants_cycles = self._paper
    self.counter = np.full(keepers, -1, np.int64)     # the paper's counter
    self.td_errors = []      # kept only when `trace` is set, for tests and inspection
    self.trace = False
    self._updated, self._td = np.zeros(keepers, bool), np.zeros(keepers)
    self._no_tiles = np.empty(0, np.int64)
    self._powers = self._discounts(1024)

  def on_cycle(self, forward_has_ball: bool) -> None:
    """The paper's counter grows in every cycle in which no forward can kick the ball."""
    if not forward_has_ball:
      self.counter[self.counter >= 0] += 1

  def _discounts(self, n: int) -> np.ndarray:
    """γ^0 .. γ^(n−1), each as this learner has always computed it.

    The cycle counter is a numpy integer, so its γ^k is numpy's power, which (with
    AVX-512) can differ in the last bit from Python's, which the paper's int counter gets.
    """
    if self._paper:
      return np.array([self.gamma ** k for k in range(n)])
    return np.array([self.gamma ** np.int64(k) for k in range(n)])

  def _settle(self, tiles, forward: int, cycle: int) -> np.ndarray:
    """The updates owed (see `_owed_updates`), recorded in `td_errors` when tracing; returns
    the deciding forward's action values, after them."""
    q = np.empty(self.keepers)
    while need := _owed_updates(self.weights, tiles, forward, cycle, self._paper, self._powers,
                                self.step_size, self.decisions, self.counter, self._updated,
                                self._td, q):
      self._powers = self._discounts(max(need, 2 * len(self._powers)))
    if self.trace:
      self.td_errors += [(int(f), float(self._td[f])) for f in np.flatnonzero(self._updated)]
    return q

  def decide(self, state, forward, cycle):
    tiles = self.coder.tiles(state)
    q = self._settle(tiles, forward, cycle) if self.learn else self.q(forward, tiles)
    action = self.choose(q)
    self.remember(forward, action, tiles, cycle)
    self.counter[forward] = 0
    return action

  def end_episode(self, cycle):
    if self.learn:
      self._settle(self._no_tiles, -1, cycle)
