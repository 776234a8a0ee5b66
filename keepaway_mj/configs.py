"""What every experiment's config shares: fields with their help, their checks, the task's settings.

An experiment's config is a frozen dataclass whose fields each carry their one default
and a help string (as in cleanrl's `dqn.py`); `keepaway_mj.cli` makes the command line
from those fields, so a default is written once, beside its field.
"""

import argparse
import dataclasses
import math
import numbers

from keepaway_mj.decisions.policies import POLICIES
from keepaway_mj.play.game import Game
from keepaway_mj.records import paths
from keepaway_mj.skills import taker
from keepaway_mj.tasks.vision import VISIONS


def option(default, help: str, *, choices=None, positive=False, non_negative=False,
           metavar=None, path=None) -> dataclasses.Field:
  """A config field with its default (`dataclasses.MISSING`: required) and help.

  Args:
    choices: the allowed values (a tuple or a `Registry`).
    positive: the value must be > 0 (an integer field: >= 1).
    non_negative: the value must be >= 0.
    metavar: the value's name in the command line's help.
    path: "folder" (to be written into; missing parents are made) or "file" (to be
      written, in an existing folder): `check` makes sure it can be, before any work.
  """
  return dataclasses.field(default=default, metadata=dict(
      help=help, choices=choices, positive=positive, non_negative=non_negative, metavar=metavar,
      path=path))


def seed_option() -> dataclasses.Field:
  """The run's seed, from which `keepaway_mj.seeding` derives all others."""
  return option(0, "the run's seed; every other seed is derived from it", non_negative=True)


def policy_option() -> dataclasses.Field:
  """The keepers' benchmark policy: the paper's hand-coded one unless set."""
  return option("hand", "the keepers' policy", choices=POLICIES)


class Config:
  """The checks `option` declares, for a dataclass config."""

  def check(self) -> None:
    """Raises ValueError naming the first field outside its choices or bounds."""
    for f in dataclasses.fields(self):
      value, meta = getattr(self, f.name), f.metadata
      if value is None and f.default is None:
        continue        # None is the field's "not set" (a learner's default, say)
      if meta.get("choices") is not None and value not in meta["choices"]:
        raise ValueError(f"{f.name} must be one of {', '.join(map(str, meta['choices']))}, "
                         f"got {value!r}")
      bound = ("positive" if meta.get("positive") else
               "non-negative" if meta.get("non_negative") else None)
      if bound and not _within(value, f.type is int, bound == "positive"):
        raise ValueError(f"{f.name} must be a {bound} {'integer' if f.type is int else 'number'}, "
                         f"got {value!r}")
      if meta.get("path") and value is not None:
        flag = "--" + f.name.replace("_", "-")
        (paths.check_folder if meta["path"] == "folder" else paths.check_file)(value, flag)


def _within(value, integer: bool, strict: bool) -> bool:
  """Whether `value` is a finite (integer) number above 0 (`strict`) or at least 0."""
  kind = numbers.Integral if integer else numbers.Real
  if isinstance(value, bool) or not isinstance(value, kind):
    return False
  return (value > 0 if strict else value >= 0) and value < math.inf


@dataclasses.dataclass(frozen=True)
class TaskConfig(Config):
  """The run's seed and the game's settings an experiment may change (defaults: `Game`'s)."""

  seed: int = seed_option()
  vision: str = option(Game.vision, "what the players see", choices=tuple(VISIONS))
  keepers: int = option(Game.keepers, "keepers (the forwards)")
  takers: int = option(Game.takers, "takers (the defenders)")
  region: float = option(Game.region, "side of the square region, m")
  takers_strategy: str = option(Game.takers_strategy, "how the takers play",
                                choices=taker.TAKERS)

  def game(self) -> Game:
    """The game this config plays (noise on, no time limit: the task's own)."""
    return Game(keepers=self.keepers, takers=self.takers, region=self.region, vision=self.vision,
                takers_strategy=self.takers_strategy)


def flag_type(kind: type, positive: bool = True):
  """An argparse `type` for a script's flag: a finite `kind` (int or float) > 0, or >= 0.

  The scripts in examples/ and benchmarks/ use it, as the experiments' configs use
  `option(positive=...)`, so nonsense such as `--hours -1` stops at parsing.
  """
  bound = "positive" if positive else "non-negative"
  what = "integer" if kind is int else "number"

  def parse(text: str):
    try:
      value = kind(text)
    except ValueError:
      raise argparse.ArgumentTypeError(f"must be a {bound} {what}, got {text!r}") from None
    if not _within(value, kind is int, positive):
      raise argparse.ArgumentTypeError(f"must be a {bound} {what}, got {text!r}")
    return value

  return parse
