"""Decision policies: what a forward does at a decision step (0 = hold, k = pass to k-th nearest).

A decision policy is a small interface: `decide(state, forward, cycle)` returns an action
index from the forward's state variables; `end_episode(cycle)` tells it an episode is over.
"""

import numpy as np

from keepaway_mj import params
from keepaway_mj.decisions import state_variables
from keepaway_mj.decisions.pass_evaluation import PassEvaluator

F = params.FRAMEWORK


class DecisionPolicy:
  """The interface learners and benchmark policies share."""

  def decide(self, state: np.ndarray, forward: int, cycle: int) -> int:
    raise NotImplementedError

  def end_episode(self, cycle: int) -> None:
    """Called once when an episode ends, after its last cycle."""


class Hold(DecisionPolicy):
  """Always HoldBall."""

  def __init__(self, keepers: int, takers: int, seed=None):
    del keepers, takers, seed

  def decide(self, state, forward, cycle):
    return 0


class Random(DecisionPolicy):
  """HoldBall or PassBall(f), uniformly at random at each decision."""

  def __init__(self, keepers: int, takers: int, seed=None):
    self.keepers = keepers
    self.random = np.random.default_rng(seed)

  def decide(self, state, forward, cycle):
    return int(self.random.integers(self.keepers))


class HandCoded2005(DecisionPolicy):
  """The 2005 framework's rule.

  dist(K1,T1) > 5 m: hold.  Else score each teammate i as 4·min_j dist(Ki,Tj) +
  min_j ang(Ki,K1,Tj) (metres plus degrees) and pass to the best if it exceeds 90.
  """

  def __init__(self, keepers: int, takers: int, seed=None):
    del seed
    self.layout = state_variables.Layout(keepers, takers)

  def decide(self, state, forward, cycle):
    L = self.layout
    if state[L.k1_t1] > F.hand2005_hold_range:
      return 0
    score = F.hand2005_dist_weight * state[L.mate_open] + state[L.mate_angle]
    best = int(np.argmax(score))
    return best + 1 if score[best] > F.hand2005_threshold else 0


class HandCoded2001(DecisionPolicy):
  """The 2001 paper's rule.

  No taker within 10 m: hold.  Else pass to teammate f if f is better placed than the
  passer and than the other teammates (farther from its nearest taker) and the pass
  evaluator, trained offline on passes simulated here, rates the pass likely to succeed
  (p ≥ 0.5).  Else hold.
  """

  def __init__(self, keepers: int, takers: int, seed=None, evaluator=None):
    del seed
    self.layout = state_variables.Layout(keepers, takers)
    self.evaluator = evaluator or PassEvaluator.load()

  def decide(self, state, forward, cycle):
    L = self.layout
    if state[L.k1_t1] > F.hand2001_hold_range:
      return 0
    openness = state[L.mate_open]
    f = int(np.argmax(openness))
    if openness[f] <= state[L.k1_t1]:
      return 0
    if self.evaluator.success_probability(state, f, L) < 0.5:
      return 0
    return f + 1


POLICIES = {"hold": Hold, "random": Random, "hand": HandCoded2001, "hand-2005": HandCoded2005}


def make(name: str, keepers: int, takers: int, seed=None) -> DecisionPolicy:
  """A benchmark policy by name: hold, random, hand or hand-2005."""
  if name not in POLICIES:
    raise ValueError(f"unknown policy {name!r}; known: {', '.join(POLICIES)}")
  return POLICIES[name](keepers, takers, seed)
