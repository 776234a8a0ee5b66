"""Learning a state-value function V^π from recorded decision steps: Monte Carlo and TD(0).

Both fit a linear function over a `TileCoder`'s tiles, streaming tiles in numba so a
data set of a million states never needs its tiles stored.  Step size α is per
update, shared across the active tiles, as for the Q-learner, and falls to α/(1 + p)
on the p-th pass over the data so later passes settle rather than chase noise.

Monte Carlo: supervised regression of V(s_t) toward the sample return G_t (LMS).
TD(0): along each episode's decision steps, V(s_t) moves toward γ^Δ·V(s_{t+1}),
where Δ is the cycles between the two steps, and the last step of an episode toward
its own return (the −1 at the end, discounted).
"""

import numpy as np

from keepaway_mj.kernels import kernel
from keepaway_mj.tilecoding import tiles_into


@kernel
def _value(w, tiles):
  v = 0.0
  for k in range(tiles.shape[0]):
    v += w[tiles[k]]
  return v


@kernel
def _tiles(x, coder, out):
  """`tiles_into` with the coder's arguments as one tuple (`TileCoder.kernel_args()`)."""
  variables, widths, starts, counts, tilings, memory = coder
  tiles_into(x, variables, widths, starts, counts, tilings, memory, out)


@kernel
def _mc_pass(x, g, order, step, w, coder, n_tiles):
  tiles = np.empty(n_tiles, np.int64)
  for i in order:
    _tiles(x[i], coder, tiles)
    delta = step * (g[i] - _value(w, tiles))
    for k in range(n_tiles):
      w[tiles[k]] += delta


@kernel
def _td_pass(x, g, cycles, episodes, gamma, step, w, coder, n_tiles):
  here = np.empty(n_tiles, np.int64)
  nxt = np.empty(n_tiles, np.int64)
  n = x.shape[0]
  for i in range(n):
    _tiles(x[i], coder, here)
    if i + 1 < n and episodes[i + 1] == episodes[i]:
      _tiles(x[i + 1], coder, nxt)
      target = gamma ** (cycles[i + 1] - cycles[i]) * _value(w, nxt)
    else:
      target = g[i]
    delta = step * (target - _value(w, here))
    for k in range(n_tiles):
      w[here[k]] += delta


@kernel
def _predict(x, w, coder, n_tiles, out):
  tiles = np.empty(n_tiles, np.int64)
  for i in range(x.shape[0]):
    _tiles(x[i], coder, tiles)
    out[i] = _value(w, tiles)


class ValueFunction:
  """A tile-coded linear V(s)."""

  def __init__(self, coder):
    self.coder = coder
    self.weights = np.zeros(coder.memory)

  def predict(self, x) -> np.ndarray:
    x = np.ascontiguousarray(x, float)
    out = np.empty(len(x))
    _predict(x, self.weights, self.coder.kernel_args(), self.coder.n_tiles, out)
    return out

  def fit_mc(self, x, returns, alpha: float, passes: int, seed: int = 0) -> "ValueFunction":
    """Monte Carlo: `passes` shuffled sweeps of LMS toward the returns."""
    x = np.ascontiguousarray(x, float)
    rng = np.random.default_rng(seed)
    for p in range(passes):
      _mc_pass(x, np.asarray(returns, float), rng.permutation(len(x)),
               alpha / self.coder.n_tiles / (1 + p), self.weights, self.coder.kernel_args(),
               self.coder.n_tiles)
    return self

  def fit_td(self, x, returns, cycles, episodes, gamma: float, alpha: float,
             passes: int) -> "ValueFunction":
    """TD(0) along each episode's decision steps (rows in time order within each episode)."""
    x = np.ascontiguousarray(x, float)
    for p in range(passes):
      _td_pass(x, np.asarray(returns, float), np.asarray(cycles, np.int64),
               np.asarray(episodes, np.int64), gamma, alpha / self.coder.n_tiles / (1 + p),
               self.weights, self.coder.kernel_args(), self.coder.n_tiles)
    return self
