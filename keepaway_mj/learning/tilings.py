"""The tilings of the papers, over the keepaway state variables.

"2001": the paper's 14 tilings: one along each of the 13 state variables, plus one
joint tiling of dist(K1,T1) and dist(K1,T2).  The paper gives no widths; we use the
2005 framework's.  "2005": the framework's 13 groups of 32 tilings.
For other team sizes the widths extend the 3v2 pattern (nearest ones finer).
"""

from keepaway_mj.decisions import state_variables
from keepaway_mj.tilecoding import DEFAULT_MEMORY, Group, TileCoder

PRESETS = ("2001", "2005")


def widths(keepers: int, takers: int) -> list[float]:
  """The framework's tile widths (m, and degrees for angles), in state-variable order."""
  near_far = lambda n, near, far: [near] + [far] * (n - 1)
  mates = keepers - 1
  return ([2.0] + near_far(mates, 2.0, 3.0) + near_far(takers, 2.0, 3.0)
          + near_far(mates, 2.0, 3.0) + [3.0] * takers + [4.0] * mates + [10.0] * mates)


def preset(name: str, keepers: int = 3, takers: int = 2, memory: int = DEFAULT_MEMORY,
           tilings=None, widths_override=None) -> TileCoder:
  """A tile coder for the named preset; `tilings` and `widths_override` change its numbers.

  Args:
    name: "2001" or "2005".
    tilings: tilings per group (default 1 for "2001", 32 for "2005").
    widths_override: one width per state variable, replacing the framework's.
  """
  if name not in PRESETS:
    raise ValueError(f"unknown tiling preset {name!r}; known: {', '.join(PRESETS)}")
  n = state_variables.count(keepers, takers)
  w = list(widths_override) if widths_override is not None else widths(keepers, takers)
  if len(w) != n:
    raise ValueError(f"need {n} tile widths for {keepers}v{takers}, got {len(w)}")
  per_group = tilings if tilings is not None else (1 if name == "2001" else 32)
  groups = [Group((v,), (w[v],), per_group) for v in range(n)]
  if name == "2001":
    layout = state_variables.Layout(keepers, takers)
    t1, t2 = layout.k1_t1, layout.k1_t1 + 1
    if takers >= 2:
      groups.append(Group((t1, t2), (w[t1], w[t2]), per_group))
  return TileCoder(groups, n, memory)
