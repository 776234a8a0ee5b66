"""The tile coder: groups of offset tilings, hashed into M weights (see the package docstring)."""

import dataclasses

import numpy as np

from keepaway_mj.kernels import kernel

_MASK = np.uint64(0xFFFFFFFFFFFFFFFF)


@dataclasses.dataclass(frozen=True)
class Group:
  """Tilings over a subset of the variables.

  Attributes:
    variables: indices into the state vector.
    widths: tile width along each of those variables, in the variables' units.
    tilings: how many offset tilings the group has.
  """

  variables: tuple
  widths: tuple
  tilings: int

  def __post_init__(self):
    if len(self.variables) == 0 or len(self.variables) != len(self.widths):
      raise ValueError(f"a group needs one width per variable, got variables {self.variables} "
                       f"and widths {self.widths}")
    if not all(w > 0 for w in self.widths):
      raise ValueError(f"tile widths must be positive, got {self.widths}")
    if not (isinstance(self.tilings, (int, np.integer)) and self.tilings >= 1):
      raise ValueError(f"a group needs at least one tiling, got {self.tilings!r}")


@kernel
def _mix(h, v):
  """Folds the integer v into the hash h (splitmix64's finaliser)."""
  z = (h ^ np.uint64(v & 0xFFFFFFFFFFFFFFFF)) * np.uint64(0x9E3779B97F4A7C15)
  z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
  z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
  return z ^ (z >> np.uint64(31))


@kernel
def tiles_into(x, variables, widths, starts, counts, tilings, memory, out):
  """Writes the active tile of every tiling of every group for state x into `out`.

  Callable from other numba kernels with `TileCoder.kernel_args()`, so a learner can
  stream tiles without materialising them for a whole data set.
  """
  k = 0
  for g in range(starts.shape[0]):
    n = tilings[g]
    for t in range(n):
      h = _mix(np.uint64(0x2545F4914F6CDD1D), g)
      h = _mix(h, t)
      for d in range(counts[g]):
        j = starts[g] + d
        q = np.int64(np.floor(x[variables[j]] / widths[j] * n))
        cell = (q + t * (2 * d + 1)) // n
        h = _mix(h, cell)
      out[k] = np.int64(h % np.uint64(memory))
      k += 1


@kernel
def _batch_tiles(x, variables, widths, starts, counts, tilings, memory, out):
  for i in range(x.shape[0]):
    tiles_into(x[i], variables, widths, starts, counts, tilings, memory, out[i])


@kernel
def values(weights, tiles):
  """Σ weights[..., tile] over the active tiles: (A, M) weights give (A,) values."""
  out = np.zeros(weights.shape[0])
  for a in range(weights.shape[0]):
    for k in range(tiles.shape[0]):
      out[a] += weights[a, tiles[k]]
  return out


@kernel
def update(weights, tiles, delta):
  """Adds `delta` to weights[tile] for every active tile (repeated tiles get it twice)."""
  for k in range(tiles.shape[0]):
    weights[tiles[k]] += delta


DEFAULT_MEMORY = 2 ** 16      # hashed weights, per action in the keepaway learners


class TileCoder:
  """Hashed tile coding of `n_variables`-dimensional states into `memory` weights."""

  def __init__(self, groups, n_variables: int, memory: int = DEFAULT_MEMORY):
    groups = list(groups)
    if not groups:
      raise ValueError("a tile coder needs at least one group of tilings")
    if not (isinstance(memory, (int, np.integer)) and memory >= 1):
      raise ValueError(f"memory must be a positive integer, got {memory!r}")
    for g in groups:
      if not all(0 <= v < n_variables for v in g.variables):
        raise ValueError(f"group variables {g.variables} out of range for {n_variables} variables")
    self.groups, self.n_variables, self.memory = tuple(groups), n_variables, int(memory)
    self._variables = np.array([v for g in groups for v in g.variables], np.int64)
    self._widths = np.array([w for g in groups for w in g.widths], float)
    self._counts = np.array([len(g.variables) for g in groups], np.int64)
    self._starts = np.concatenate([[0], np.cumsum(self._counts)[:-1]]).astype(np.int64)
    self._tilings = np.array([g.tilings for g in groups], np.int64)
    self.n_tiles = int(self._tilings.sum())

  def tiles(self, x) -> np.ndarray:
    """The (n_tiles,) active tile indices of one state."""
    x = np.asarray(x, float)
    if x.shape != (self.n_variables,):
      raise ValueError(f"a state must have shape ({self.n_variables},), got {x.shape}")
    out = np.empty(self.n_tiles, np.int64)
    tiles_into(x, *self.kernel_args(), out)
    return out

  def tiles_batch(self, x) -> np.ndarray:
    """The (N, n_tiles) active tile indices of N states."""
    x = np.asarray(x, float)
    if x.ndim != 2 or x.shape[1] != self.n_variables:
      raise ValueError(f"states must have shape (N, {self.n_variables}), got {x.shape}")
    out = np.empty((x.shape[0], self.n_tiles), np.int64)
    _batch_tiles(x, *self.kernel_args(), out)
    return out

  def kernel_args(self) -> tuple:
    """(variables, widths, starts, counts, tilings, memory): `tiles_into`'s arguments."""
    return (self._variables, self._widths, self._starts, self._counts, self._tilings, self.memory)
