"""The state variables, from one forward's perspective (reference, "State variables").

K1 is the forward with the ball, K2.. its teammates and T1.. the takers, each sorted
by distance to K1; C is the centre of the region.  For K keepers and T takers there
are 4K + 2T − 3:

  dist(K1,C); dist(K1,Ki) for i ≥ 2; dist(K1,Tj); dist(Ki,C) for i ≥ 2; dist(Tj,C);
  min_j dist(Ki,Tj) for i ≥ 2; min_j ang(Ki,K1,Tj) for i ≥ 2 (degrees, unsigned).
"""

import math

import numpy as np

from keepaway_mj.kernels import kernel


def count(keepers: int, takers: int) -> int:
  """Number of state variables for K keepers and T takers."""
  return 4 * keepers + 2 * takers - 3


def names(keepers: int, takers: int) -> list[str]:
  """Readable names, in order."""
  mates, opps = range(2, keepers + 1), range(1, takers + 1)
  return (["dist(K1,C)"] + [f"dist(K1,K{i})" for i in mates] + [f"dist(K1,T{j})" for j in opps]
          + [f"dist(K{i},C)" for i in mates] + [f"dist(T{j},C)" for j in opps]
          + [f"min_dist(K{i},T)" for i in mates] + [f"min_ang(K{i},K1,T)" for i in mates])


class Layout:
  """Where each group of state variables sits, for K keepers and T takers."""

  def __init__(self, keepers: int, takers: int):
    k, t = keepers - 1, takers
    self.k1_t1 = 1 + k                                         # dist(K1,T1)
    self.k1_mates = slice(1, 1 + k)                            # dist(K1,Ki)
    self.mate_centre = slice(1 + k + t, 1 + 2 * k + t)         # dist(Ki,C)
    self.mate_open = slice(1 + 2 * k + 2 * t, 1 + 3 * k + 2 * t)   # min_j dist(Ki,Tj)
    self.mate_angle = slice(1 + 3 * k + 2 * t, 1 + 4 * k + 2 * t)  # min_j ang(Ki,K1,Tj)


@kernel
def by_distance(pos, origin, first, last):
  """Object indices in [first, last), except `origin`, sorted by distance to object `origin`."""
  idx = np.array([j for j in range(first, last) if j != origin])
  d = np.empty(idx.shape[0])
  for n in range(idx.shape[0]):
    d[n] = (pos[idx[n], 0] - pos[origin, 0]) ** 2 + (pos[idx[n], 1] - pos[origin, 1]) ** 2
  return idx[np.argsort(d, kind="mergesort")]


@kernel
def _dist(pos, a, b):
  return math.sqrt((pos[a, 0] - pos[b, 0]) ** 2 + (pos[a, 1] - pos[b, 1]) ** 2)


@kernel
def _dist_c(pos, a):
  return math.sqrt(pos[a, 0] ** 2 + pos[a, 1] ** 2)


@kernel
def _angle_deg(pos, a, vertex, b):
  """Unsigned angle a–vertex–b in degrees."""
  ax, ay = pos[a, 0] - pos[vertex, 0], pos[a, 1] - pos[vertex, 1]
  bx, by = pos[b, 0] - pos[vertex, 0], pos[b, 1] - pos[vertex, 1]
  return abs(math.degrees(math.atan2(ax * by - ay * bx, ax * bx + ay * by)))


@kernel
def state_variables(pos, k1, keepers):
  """The 4K + 2T − 3 state variables for forward object `k1` (objects: ball, keepers, takers).

  Returns (variables, teammates): `teammates` are the teammates' object indices from
  nearest to farthest, so PassBall(k) goes to teammates[k − 1].
  """
  mates = by_distance(pos, k1, 1, keepers + 1)
  opps = by_distance(pos, k1, keepers + 1, pos.shape[0])
  out = np.empty(4 * (mates.shape[0] + 1) + 2 * opps.shape[0] - 3)
  n = 0
  out[n] = _dist_c(pos, k1)
  n += 1
  for m in mates:
    out[n] = _dist(pos, k1, m)
    n += 1
  for t in opps:
    out[n] = _dist(pos, k1, t)
    n += 1
  for m in mates:
    out[n] = _dist_c(pos, m)
    n += 1
  for t in opps:
    out[n] = _dist_c(pos, t)
    n += 1
  for m in mates:
    out[n] = min([_dist(pos, m, t) for t in opps])
    n += 1
  for m in mates:
    out[n] = min([_angle_deg(pos, m, k1, t) for t in opps])
    n += 1
  return out, mates
