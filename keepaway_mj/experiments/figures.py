"""What every figure and table shares: readable labels, window names, the overflow bin, saving.

A setting's label is made here and only here, so a plot's legend and a table's row say the
same thing: `label({"alpha": 1/32})` is "α = 1/32", `label({"learner": "q", "tilings":
"2001", "vision": "full"})` is "Q-learning, 2001 tilings, full vision".  A window is named
for what it holds ("last 380 episodes" for runs shorter than a 1,000-episode window), and
a histogram's last bin, which holds the tail, carries its share (`tail_share`).
"""

import math

import numpy as np

from keepaway_mj import atomic
from keepaway_mj.learning import LEARNERS
from keepaway_mj.skills import taker

SYMBOLS = {"alpha": "α", "gamma": "γ", "epsilon": "ε", "lam": "λ"}
GAME = ("keepers", "takers", "region")      # labelled together: "4v3 on 25 m"
DPI = 150


def number(x, fraction: bool = False) -> str:
  """A setting's number as the paper writes it: 0.99, 25; with `fraction`, a power of two's
  inverse as 1/32 (the paper's step sizes)."""
  if fraction and isinstance(x, float) and 0 < x < 1 and math.log2(1 / x).is_integer():
    return f"1/{round(1 / x)}"
  return f"{x:g}" if isinstance(x, float) else str(x)


def learner_label(name: str) -> str:
  """A learner's registered label without its gloss: "Q-learning", "SMDP Sarsa(λ)"."""
  return LEARNERS.label(name).split(" (")[0]


def _game(settings: dict) -> str:
  keepers, takers, region = (settings.get(k) for k in GAME)
  teams = (f"{keepers}v{takers}" if keepers is not None and takers is not None else
           f"{keepers} keepers" if keepers is not None else
           f"{takers} takers" if takers is not None else "")
  where = "" if region is None else f"{number(float(region))} m"
  return " on ".join(part for part in (teams, where) if part)


def _part(key: str, value) -> str:
  if key in SYMBOLS:
    return f"{SYMBOLS[key]} = {number(value, fraction=key == 'alpha')}"
  if key == "learner":
    return learner_label(value)
  if key == "tilings":
    return f"{value} tilings"
  if key == "vision":
    return f"{value} vision"
  if key == "takers_strategy":
    return f"{value} takers"
  if key == "memory":
    if value > 0 and math.log2(value).is_integer():
      return f"2^{round(math.log2(value))} tiles per action"
    return f"{value:,} tiles per action"
  if key == "window":
    return f"window of {value:,} episodes"
  if key == "init_from":
    return f"started from {value}"
  return f"{key.replace('_', ' ')} {value}"


def label(settings: dict) -> str:
  """A setting's label from its values, in their order ("" for none); the game's size, count
  and region read together ("4v3 on 25 m")."""
  parts, game_done = [], False
  for key, value in settings.items():
    if key in GAME:
      if not game_done:
        parts.append(_game(settings))
        game_done = True
    elif value is not None:
      parts.append(_part(key, value))
  return ", ".join(parts)


def common(settings: dict) -> dict:
  """The values every setting of {name: settings} has alike (all of one setting's)."""
  values = list(settings.values())
  return {k: v for k, v in (values[0] if values else {}).items()
          if all(k in s and s[k] == v for s in values)}


def labels(settings: dict) -> tuple[dict, str]:
  """({name: label}, common): each setting of {name: settings} labelled by what sets it apart
  from the others, and the label of what they all share ("" when there is one setting: its
  label says everything)."""
  if len(settings) < 2:
    return {name: label(s) or name for name, s in settings.items()}, ""
  shared = common(settings)
  own = {name: label({k: v for k, v in s.items() if k not in shared})
         for name, s in settings.items()}
  if not all(own.values()):     # one differs only by lacking a value: say everything
    return {name: label(s) or name for name, s in settings.items()}, ""
  return own, label(shared)


def game_settings(game) -> dict:
  """A game's settings as `label` reads them (the takers' strategy only when not the default)."""
  s = {"keepers": game.keepers, "takers": game.takers, "region": game.region,
       "vision": game.vision}
  return s if game.takers_strategy == taker.DEFAULT else {**s, "takers_strategy":
                                                          game.takers_strategy}


def window(which: str, size: int, episodes) -> str:
  """The episodes a mean over the `which` ("first" or "last") `size` of runs of `episodes`
  holds: "last 1,000 episodes", or "last 380 episodes" (or "last 380–402") for shorter runs."""
  if which not in ("first", "last"):
    raise ValueError(f"which must be 'first' or 'last', got {which!r}")
  held = sorted({min(size, e) for e in episodes}) or [size]
  count = f"{held[0]:,}" if len(held) == 1 else f"{held[0]:,}–{held[-1]:,}"
  return f"{which} {count} episode{'' if held == [1] else 's'}"


def tail_share(values, edge: float) -> float:
  """The share of `values` at or above `edge`: what a histogram's last bin holds when it is
  the tail from `edge` on (nan for none)."""
  x = np.asarray(values, dtype=float)
  return float(np.mean(x >= edge)) if len(x) else math.nan


def save(fig, path) -> None:
  """Saves a figure atomically, its canvas grown to every title, label and legend (none clipped)."""
  atomic.save_figure(fig, path, dpi=DPI, bbox_inches="tight")
