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
