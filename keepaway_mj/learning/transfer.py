"""Transfer between team sizes: a learner's weights from K v T as the start of K' v T'.

After Taylor, Stone & Liu (2007), transfer via inter-task mapping for a CMAC: each state
variable of the target task is mapped to its counterpart in the source task, the nearest
one the source has (a fourth keeper's to the third's, a third taker's to the second's):

  dist(K1,C) → dist(K1,C);  dist(K1,Ki) → dist(K1,K_min(i,K));  dist(K1,Tj) → dist(K1,T_min(j,T));
  dist(Ki,C), min_dist(Ki,T), min_ang(Ki,K1,T) likewise;  dist(Tj,C) → dist(T_min(j,T),C);

each action to its own or the farthest pass the source has (Pass(k) → Pass(min(k, K − 1))),
and each forward to its own or the source's last.  Every target tile then takes the
weight of the source tile that covers the same values of the mapped variables (the mean of
them, where hashing makes several tiles share a weight).  That needs the mapped tilings to agree (widths and tilings per group), as the presets' do.
"""

import re

import numpy as np

from keepaway_mj.decisions import state_variables


def variable_map(source: tuple, target: tuple) -> list:
  """For each of target (K', T')'s state variables, the index of its source (K, T) counterpart."""
  (k, t), (k2, t2) = source, target
  if not (2 <= k <= k2 and 1 <= t <= t2):
    raise ValueError(f"transfer maps a team onto one at least as large, got {k}v{t} → {k2}v{t2}")
  names = {name: i for i, name in enumerate(state_variables.names(k, t))}

  def nearest(m):           # K4 → K3 and T3 → T2 for a 3v2 source; K1..K3, T1, T2 stay
    return f"{m[1]}{min(int(m[2]), k if m[1] == 'K' else t)}"

  return [names[re.sub(r"([KT])(\d+)", nearest, name)] for name in state_variables.names(k2, t2)]


def action_map(source_keepers: int, target_keepers: int) -> list:
  """For each target action, its source action: Hold to Hold, Pass(k) to Pass(min(k, K − 1))."""
  return [min(a, source_keepers - 1) for a in range(target_keepers)]


def _tiles(coder, group: int, values: np.ndarray) -> np.ndarray:
  """Group's active tiles (N, tilings) at the N rows of `values` (its variables' values)."""
  g = coder.groups[group]
  states = np.zeros((len(values), coder.n_variables))
  states[:, list(g.variables)] = values
  first = sum(h.tilings for h in coder.groups[:group])
  return coder.tiles_batch(states)[:, first:first + g.tilings]


def _grid(group, highs) -> np.ndarray:
  """Values of the group's variables that reach every tile of every tiling up to `highs`."""
  axes = [np.arange(0.0, high + width, width / (2 * group.tilings))
          for width, high in zip(group.widths, highs)]
  return np.stack(np.meshgrid(*axes, indexing="ij"), -1).reshape(-1, len(axes))


def transfer(weights: np.ndarray, source_coder, target_coder, source: tuple, target: tuple,
             highs) -> np.ndarray:
  """The target learner's start: (K', K', M') weights made from the source's (K, K, M).

  Args:
    weights: the source learner's weights, (forward, action, tile).
    source_coder, target_coder: their tile coders.
    source, target: (keepers, takers) of each task.
    highs: the largest value of each target state variable to reach (distances up to the
      region's diagonal, angles up to 180°).
  """
  variables = variable_map(source, target)
  actions = action_map(source[0], target[0])
  forwards = [min(f, source[0] - 1) for f in range(target[0])]
  by_variables = {g.variables: i for i, g in enumerate(source_coder.groups)}
  # Tiles that hash to one target weight share it: it takes the mean of their sources.
  total = np.zeros((target[0], target[0], target_coder.memory))
  count = np.zeros(target_coder.memory)
  for i, g in enumerate(target_coder.groups):
    mapped = tuple(variables[v] for v in g.variables)
    j = by_variables.get(mapped)
    if j is None:
      raise ValueError(f"the source tile coder has no group over {mapped}, the counterpart of "
                       f"the target's {g.variables}")
    h = source_coder.groups[j]
    if (h.widths, h.tilings) != (g.widths, g.tilings):
      raise ValueError(f"the target's tiles over {g.variables} (widths {g.widths}, "
                       f"{g.tilings} tilings) differ from the source's over {mapped} "
                       f"(widths {h.widths}, {h.tilings} tilings): no tile maps onto another")
    values = _grid(g, [highs[v] for v in g.variables])
    pairs = np.unique(np.stack([_tiles(target_coder, i, values).ravel(),
                                _tiles(source_coder, j, values).ravel()]), axis=1)
    to, frm = pairs
    np.add.at(count, to, 1.0)
    for f, f_source in enumerate(forwards):
      for a, a_source in enumerate(actions):
        np.add.at(total[f, a], to, weights[f_source, a_source, frm])
  return np.divide(total, count, out=np.zeros_like(total), where=count > 0)


def highs(keepers: int, takers: int, region: float) -> np.ndarray:
  """The largest value of each state variable: the region's diagonal, or 180°."""
  high = np.full(state_variables.count(keepers, takers), region * np.sqrt(2.0))
  high[state_variables.Layout(keepers, takers).mate_angle] = 180.0
  return high
