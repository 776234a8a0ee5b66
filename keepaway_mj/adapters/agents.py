"""What the PettingZoo envs share: the check that a step's actions name the live agents."""

from collections.abc import Mapping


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
