"""Named choices of one kind, registered once, in the style of dm_control's `@SUITE.add`.

Each kind (tasks, decision policies, learners, experiments) has one `Registry` in the
module that defines its members, and every listing of that kind (command-line choices,
benchmark tables, Figure 7, docs) iterates it.  Add a member there and it shows up
everywhere:

  POLICIES = Registry("policy")

  @POLICIES.add("hold", label="Always Hold", tags=("figure7",))
  class Hold(DecisionPolicy): ...
"""

import dataclasses


@dataclasses.dataclass(frozen=True)
class Entry:
  """One registered choice: the object, its display label and its tags."""

  value: object
  label: str
  tags: tuple[str, ...]


class Registry:
  """Choices of one kind by name, in registration order.

  Iterating yields the names; `registry[name]` is the registered object; `in` works, so
  a registry can be argparse's `choices`.
  """

  def __init__(self, kind: str, members: dict | None = None):
    """A registry of `kind` (a word for error messages), optionally with `members` by name."""
    self.kind = kind
    self._entries: dict[str, Entry] = {}
    for name, value in (members or {}).items():
      self.add(name)(value)

  def add(self, name: str, label: str | None = None, tags=()):
    """A decorator that registers its argument under `name` and returns it unchanged."""
    def register(value):
      if name in self._entries:
        raise ValueError(f"{self.kind} {name!r} is registered twice")
      self._entries[name] = Entry(value, label or name, tuple(tags))
      return value
    return register

  def __getitem__(self, name: str):
    return self.entry(name).value

  def entry(self, name: str) -> Entry:
    """The entry under `name`, or ValueError naming the known ones."""
    if name not in self._entries:
      raise ValueError(f"unknown {self.kind} {name!r}; known: {', '.join(self._entries)}")
    return self._entries[name]

  def label(self, name: str) -> str:
    return self.entry(name).label

  def tagged(self, tag: str) -> tuple[str, ...]:
    """The names carrying `tag`, in registration order."""
    return tuple(n for n, e in self._entries.items() if tag in e.tags)

  def __contains__(self, name) -> bool:
    return name in self._entries

  def __iter__(self):
    return iter(self._entries)

  def __len__(self) -> int:
    return len(self._entries)
