"""The paper's Q-learning (Section 6), each forward on its own, in the SMDP of decision steps.

Per forward, with counter = cycles since its last decision:

  when the ball is kickable for it (a decision step):
      if it owes an update: UpdateRL(0) with its own state;
      LastAction = argmax_a Q(a, state) (ε-greedy), LastVariables = state;
  when the ball becomes kickable for another forward (that forward decides):
      if it owes an update: UpdateRL(0) with the other forward's state and action values;
  at the episode's end: if it owes an update, UpdateRL(−1);

  UpdateRL(r): TdError = r·γ^(counter−1) + γ^counter·max_a Q(a, s′) − Q(LastAction, LastVariables)

with no bootstrap term at the end of the episode.  The paper's counter grows only
in cycles in which nobody can kick the ball, which would leave consecutive Hold
decisions and a ball taken while a keeper still touches it without any update; we
count every cycle since the decision, so the value of a state approximates −γ^(cycles
to the end − 1), the return of Section 5.
"""

from keepaway_mj.learning.base import TileLearner


class QLearner(TileLearner):
  """Per-forward SMDP Q-learning with hashed tile coding (the paper's algorithm)."""

  kind = "q"

  def __init__(self, keepers, coder, alpha=0.125, gamma=0.99, epsilon=0.0, seed=None, learn=True):
    super().__init__(keepers, coder, alpha, gamma, epsilon, seed, learn)
    self.td_errors = []      # kept only when `trace` is set, for tests and inspection
    self.trace = False

  def _update_rl(self, forward: int, reward: float, cycle: int, next_q=None) -> None:
    counter = cycle - self.last_cycle[forward]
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
        if self.pending[f]:
          # The forward's own next decision, or the ball reaching another forward.
          self._update_rl(f, 0.0, cycle, self.q(f, tiles))
    q = self.q(forward, tiles)
    action = self.choose(q)
    if self.learn:
      self.remember(forward, action, tiles, cycle)
    else:
      self.action_counts[action] += 1
    return action

  def end_episode(self, cycle):
    if self.learn:
      for f in range(self.keepers):
        if self.pending[f]:
          self._update_rl(f, -1.0, cycle)
