"""Decision policies: what a forward does at a decision step (0 = hold, k = pass to k-th nearest).

A decision policy is a small interface: `decide(state, forward, cycle)` returns an action
index from the forward's state variables; `end_episode(cycle)` tells it an episode is over.
"""

import numpy as np

from keepaway_mj import params
from keepaway_mj.decisions import pass_evaluation, state_variables
from keepaway_mj.decisions.pass_evaluation import PassEvaluator
from keepaway_mj.kernels import kernel
from keepaway_mj.registry import Registry

F = params.FRAMEWORK
# The benchmark policies; those tagged "figure7" are the paper's Figure-7 lines.
POLICIES = Registry("policy")


class DecisionPolicy:
  """The interface learners and benchmark policies share.

  A policy that also needs to know, every cycle, whether any forward can kick the ball
  (the paper's Q-learning counter does) sets `wants_cycles = True` and gets
  `on_cycle(forward_has_ball)` from the runner before the cycle's decisions.
  """

  wants_cycles = False

  def decide(self, state: np.ndarray, forward: int, cycle: int) -> int:
    raise NotImplementedError

  def end_episode(self, cycle: int) -> None:
    """Called once when an episode ends, after its last cycle."""


@POLICIES.add("hold", label="Always Hold", tags=("figure7",))
class Hold(DecisionPolicy):
  """Always HoldBall."""

  def __init__(self, keepers: int, takers: int, seed=None):
    del keepers, takers, seed

  def decide(self, state, forward, cycle):
    return 0


@POLICIES.add("random", label="Random", tags=("figure7",))
class Random(DecisionPolicy):
  """HoldBall or PassBall(f), uniformly at random at each decision."""

  def __init__(self, keepers: int, takers: int, seed=None):
    self.keepers = keepers
    self.random = np.random.default_rng(seed)

  def decide(self, state, forward, cycle):
    return int(self.random.integers(self.keepers))


@kernel
def _hand2005(state, k1_t1, mate_open, mate_angle, hold_range, dist_weight, threshold):
  """The 2005 rule on one state vector; returns the action."""
  if state[k1_t1] > hold_range:
    return 0
  best, best_score = 0, -np.inf
  for i in range(mate_open.shape[0]):
    score = dist_weight * state[mate_open[i]] + state[mate_angle[i]]
    if score > best_score:
      best, best_score = i, score
  return best + 1 if best_score > threshold else 0


@kernel
def _hand2001(state, k1_t1, mate_open, features, mean, std, weights, bias, hold_range):
  """The 2001 rule on one state vector; `features` are the evaluator's (mates, 5) indices."""
  if state[k1_t1] > hold_range:
    return 0
  f, best = 0, -np.inf
  for i in range(mate_open.shape[0]):
    if state[mate_open[i]] > best:
      f, best = i, state[mate_open[i]]
  if best <= state[k1_t1]:
    return 0
  z = bias
  for n in range(features.shape[1]):
    z += weights[n] * (state[features[f, n]] - mean[n]) / std[n]
  return f + 1 if z >= 0.0 else 0          # σ(z) ≥ 0.5


def _indices(part: slice) -> np.ndarray:
  return np.arange(part.start, part.stop)


@POLICIES.add("hand", label="Hand-coded (2001)", tags=("figure7",))
class HandCoded2001(DecisionPolicy):
  """The 2001 paper's rule.

  No taker within 10 m: hold.  Else pass to teammate f if f is better placed than the
  passer and than the other teammates (farther from its nearest taker) and the pass
  evaluator, trained offline on passes simulated here, rates the pass likely to succeed
  (p ≥ 0.5).  Else hold.
  """

  def __init__(self, keepers: int, takers: int, seed=None, evaluator=None):
    del seed
    L = state_variables.Layout(keepers, takers)
    self.evaluator = evaluator or PassEvaluator.load()
    e = self.evaluator
    features = np.array([pass_evaluation.feature_indices(f, L) for f in range(keepers - 1)])
    self._args = (L.k1_t1, _indices(L.mate_open), features, e.mean, e.std, e.weights, e.bias,
                  F.hand2001_hold_range)

  def decide(self, state, forward, cycle):
    return _hand2001(state, *self._args)


@POLICIES.add("hand-2005", label="Hand-coded (2005 rule)")
class HandCoded2005(DecisionPolicy):
  """The 2005 framework's rule.

  dist(K1,T1) > 5 m: hold.  Else score each teammate i as 4·min_j dist(Ki,Tj) +
  min_j ang(Ki,K1,Tj) (metres plus degrees) and pass to the best if it exceeds 90.
  """

  def __init__(self, keepers: int, takers: int, seed=None):
    del seed
    L = state_variables.Layout(keepers, takers)
    self._args = (L.k1_t1, _indices(L.mate_open), _indices(L.mate_angle),
                  F.hand2005_hold_range, F.hand2005_dist_weight, F.hand2005_threshold)

  def decide(self, state, forward, cycle):
    return _hand2005(state, *self._args)


def make(name: str, keepers: int, takers: int, seed=None) -> DecisionPolicy:
  """A benchmark policy by its name in `POLICIES`."""
  return POLICIES[name](keepers, takers, seed)
