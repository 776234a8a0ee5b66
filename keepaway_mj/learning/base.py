"""What both learners share: per-forward tile-coded action values, action choice, saving.

Each forward has its own weights: one linear approximator per action (hold, pass to
the nearest teammate, pass to the next ...), all over the same tiles.  Values start
at 0.  Learning rate convention: α is per update and shared across the active tiles,
so each of the n active tiles of the updated action moves by α·δ/n and the action's
value moves by exactly α·δ (less any hash collisions within the state's tiles).
"""

import functools
import inspect
import json

import numpy as np

from keepaway_mj.decisions.policies import DecisionPolicy
from keepaway_mj.kernels import kernel
from keepaway_mj.registry import Registry
from keepaway_mj.tilecoding import update, values

LEARNERS = Registry("learner")
# Settings a learner may take; each learner's constructor holds its own defaults for them.
OPTIONS = ("alpha", "gamma", "epsilon", "lam", "counter")


@kernel
def greedy(q):
  """(the first action of highest value, how many share that value); 0 of them if q has NaN."""
  best, ties = 0, 1
  for a in range(1, q.shape[0]):
    if q[a] > q[best]:
      best, ties = a, 1
    elif q[a] == q[best]:
      ties += 1
  for a in range(q.shape[0]):
    if np.isnan(q[a]):
      return best, 0
  return best, ties


@functools.cache
def _decisions_dtype(keepers: int, n_tiles: int) -> np.dtype:
  """Each forward's last decision, as one record a kernel takes in one argument; one dtype
  object per size, as numba knows a record dtype by identity (see `constants._dtype`).
  `pending` is a flag held as uint8: numba's records hold no bool arrays."""
  return np.dtype([("pending", np.uint8, (keepers,)), ("last_action", np.int64, (keepers,)),
                   ("last_cycle", np.int64, (keepers,)),
                   ("last_tiles", np.int64, (keepers, n_tiles))])


def defaults(learner_class) -> dict:
  """The learner's default for each of `OPTIONS` it takes, read from its constructor."""
  parameters = inspect.signature(learner_class).parameters
  return {name: parameters[name].default for name in OPTIONS if name in parameters}


class TileLearner(DecisionPolicy):
  """Per-forward action values over a `TileCoder`, chosen ε-greedily with random tie-breaks."""

  def __init__(self, keepers: int, coder, alpha: float, gamma: float, epsilon: float,
               seed=None, learn: bool = True):
    for name, value, lo, hi in (("alpha", alpha, 0.0, 1.0), ("gamma", gamma, 0.0, 1.0),
                                ("epsilon", epsilon, 0.0, 1.0)):
      if not (isinstance(value, (int, float)) and lo <= value <= hi) or (
          name == "alpha" and value == 0):
        raise ValueError(f"{name} must be in {'(' if name == 'alpha' else '['}{lo:g}, {hi:g}], "
                         f"got {value!r}")
    if alpha / coder.n_tiles < np.finfo(float).tiny:     # subnormal: updates would round away
      raise ValueError(f"alpha {alpha!r} is too small: its step per active tile (alpha / "
                       f"{coder.n_tiles} tiles) is below {np.finfo(float).tiny:.3g}")
    self.keepers, self.coder = keepers, coder
    self.alpha, self.gamma, self.epsilon, self.learn = float(alpha), float(gamma), float(epsilon), learn
    self.weights = np.zeros((keepers, keepers, coder.memory))     # (forward, action, tile)
    self.random = np.random.default_rng(seed)
    self.step_size = self.alpha / coder.n_tiles
    self.action_counts = np.zeros(keepers, np.int64)               # decisions per action
    self.decisions = np.zeros(1, _decisions_dtype(keepers, coder.n_tiles))
    last = self.decisions[0]
    self.pending = last["pending"]                                 # an update is owed
    self.last_action, self.last_cycle = last["last_action"], last["last_cycle"]
    self.last_tiles = last["last_tiles"]

  def q(self, forward: int, tiles) -> np.ndarray:
    """Every action's value for `forward` at a state's tiles."""
    return values(self.weights[forward], tiles)

  def choose(self, q: np.ndarray) -> int:
    """ε-greedy over q; ties (all of them, at first) broken at random."""
    if self.learn and self.epsilon > 0 and self.random.random() < self.epsilon:
      return int(self.random.integers(len(q)))
    best, ties = greedy(q)
    if ties == 1:
      return best
    return int(self.random.choice(np.flatnonzero(q == q.max())))

  def remember(self, forward: int, action: int, tiles, cycle: int) -> None:
    """Counts the decision and, when learning, records it for the update it will be owed."""
    if not self.learn:
      self.action_counts[action] += 1
      return
    self.pending[forward] = True
    self.last_action[forward] = action
    self.last_tiles[forward] = tiles
    self.last_cycle[forward] = cycle
    self.action_counts[action] += 1

  def adjust(self, forward: int, td_error: float) -> None:
    """Moves the value of the forward's last (action, state) by α·td_error."""
    update(self.weights[forward, self.last_action[forward]], self.last_tiles[forward],
           self.step_size * td_error)

  def state(self) -> dict:
    """Arrays to checkpoint (the learner is between episodes, so nothing is pending)."""
    return {"weights": self.weights, "action_counts": self.action_counts,
            "learner_random": np.array(json.dumps(self.random.bit_generator.state))}

  def load_state(self, saved) -> None:
    """Restores what `state` returned, after checking its shapes."""
    w = saved["weights"]
    if w.shape != self.weights.shape:
      raise ValueError(f"checkpoint weights have shape {w.shape}, expected {self.weights.shape}")
    if not np.isfinite(w).all():
      raise ValueError("checkpoint weights are not finite (NaN or inf)")
    self.weights[...] = w
    self.action_counts[...] = saved["action_counts"]
    self.random.bit_generator.state = json.loads(str(saved["learner_random"]))
    self.pending[:] = False
