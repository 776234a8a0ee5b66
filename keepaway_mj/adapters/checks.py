"""What the adapters share: the checks of their arguments and of a step's agents."""

import numbers
from collections.abc import Mapping

import numpy as np


def check_agents(actions, agents: list, each: str) -> None:
  """ValueError unless `actions` is a dict with one entry for every live agent in `agents`
  and no other; `each` says how often an agent acts (for the message)."""
  if not isinstance(actions, Mapping):
    raise ValueError(f"actions must be a dict from agent name to its action, got "
                     f"{type(actions).__name__}")
  unknown = sorted(map(str, set(actions) - set(agents)))
  if unknown:
    raise ValueError(f"actions for unknown or finished agents {unknown}; live: {agents}")
  missing = [a for a in agents if a not in actions]
  if missing:
    raise ValueError(f"no action for {missing}; every live agent acts {each}")


def check_render_mode(render_mode, metadata: dict, hint: str = "") -> None:
  """ValueError unless `render_mode` is None or one of the env's `metadata["render_modes"]`."""
  if render_mode is not None and render_mode not in metadata["render_modes"]:
    raise ValueError(f"render_mode must be None or one of {metadata['render_modes']}, got "
                     f"{render_mode!r}{hint}")


def check_seed(seed) -> int | None:
  """The seed as an int (None stays None); ValueError unless a non-negative integer."""
  if seed is None:
    return None
  if isinstance(seed, (bool, np.bool_)) or not isinstance(seed, numbers.Integral) or seed < 0:
    raise ValueError(f"seed must be a non-negative integer or None, got {seed!r}")
  return int(seed)


def check_decision(action, keepers: int, who: str = "") -> int:
  """The decision as an int; ValueError unless an integer 0 (hold) .. keepers − 1 (pass to the
  k-th nearest teammate): a Python or numpy integer, or a 0-d integer array (not a masked one)."""
  if type(action) is np.ndarray and action.shape == () and np.issubdtype(action.dtype, np.integer):
    action = action.item()
  if isinstance(action, (bool, np.bool_)) or not isinstance(action, numbers.Integral) or not (
      0 <= action < keepers):
    raise ValueError(f"{who}an action must be an integer in [0, {keepers - 1}] (0 = hold, k = pass "
                     f"to the k-th nearest teammate), got {action!r} of type "
                     f"{type(action).__name__}")
  return int(action)


def check_flat_action(action, names: tuple, who: str = "") -> np.ndarray:
  """The flat action as a float64 array; ValueError unless an array-like of real numbers of
  shape (len(names),), each finite and in [-1, 1] (`names` name the entries, for the message)."""
  if isinstance(action, np.ma.MaskedArray):
    raise ValueError(f"{who}a flat action is a masked array, whose mask would be ignored; pass "
                     "a plain array")
  try:
    a = np.asarray(action)
  except Exception as e:      # ragged lists and the like
    raise ValueError(f"{who}a flat action must be an array of shape ({len(names)},): {e}") from None
  if a.shape != (len(names),):
    raise ValueError(f"{who}a flat action must be an array of shape ({len(names)},) holding "
                     f"{', '.join(names)}; got {type(action).__name__} of shape {a.shape}")
  if a.dtype.kind not in "iuf":
    raise ValueError(f"{who}a flat action must hold real numbers in [-1, 1]; got dtype {a.dtype}")
  bad = np.flatnonzero(~((a >= -1.0) & (a <= 1.0)))      # NaN fails both
  if bad.size:
    i = bad[0]
    raise ValueError(f"{who}flat action entry {i} ({names[i]}) must be a finite number in "
                     f"[-1, 1], got {a[i].item()!r}")
  return a.astype(np.float64)


def check_max_cycles(max_cycles) -> int | None:
  """The cycle limit as an int (None stays None: no limit); ValueError unless a positive integer."""
  if max_cycles is None:
    return None
  if (isinstance(max_cycles, (bool, np.bool_)) or not isinstance(max_cycles, numbers.Integral)
      or max_cycles < 1):
    raise ValueError(f"max_cycles must be a positive integer number of cycles or None (no "
                     f"limit), got {max_cycles!r}")
  return int(max_cycles)
