"""A sweep's grid: its settings from "SETTING=V1,V2" items, their names, and the seeds they share."""

import dataclasses
import itertools
import typing

from keepaway_mj import seeding
from keepaway_mj.experiments import learning

LEARN_FIELDS = {f.name: f for f in dataclasses.fields(learning.LearnConfig)}
OWN_FLAGS = {"seed": "--seeds and --seed", "hours": "--hours"}    # set for the whole sweep


def parse(items) -> list:
  """The grid's axes from "SETTING=V1,V2" items: a list of [{setting: value}, ...], one per item.

  Settings joined by "+" vary together: "learner+tilings=q+2001,sarsa+2005" is one axis
  of two points.  Each value is of its LearnConfig field's type.
  """
  axes, seen = [], set()
  for item in items:
    key, sep, values = item.partition("=")
    keys = [k.strip().replace("-", "_") for k in key.split("+")]
    if not sep or not all(keys) or not values.strip():
      raise ValueError(f"grid item {item!r} is not SETTING=VALUE[,VALUE...]")
    for k in keys:
      if k in OWN_FLAGS:
        raise ValueError(f"grid: {k} is set for the whole sweep by {OWN_FLAGS[k]}")
      if k not in LEARN_FIELDS:
        known = ", ".join(f for f in LEARN_FIELDS if f not in OWN_FLAGS)
        raise ValueError(f"grid: unknown learn setting {k!r}; known: {known}")
      if k in seen:
        raise ValueError(f"grid: {k} is given twice")
      seen.add(k)
    points = []
    for point in values.split(","):
      parts = point.split("+")
      if len(parts) != len(keys):
        raise ValueError(f"grid: {point!r} needs {len(keys)} values joined by + for {key}")
      points.append({k: _value(LEARN_FIELDS[k], v.strip()) for k, v in zip(keys, parts)})
    if len({tuple(p.values()) for p in points}) != len(points):
      raise ValueError(f"grid: {key} repeats a value in {values!r}")
    axes.append(points)
  return axes


def _value(field: dataclasses.Field, text: str):
  kind = next((t for t in typing.get_args(field.type) if t is not type(None)), field.type)
  try:
    return kind(text)
  except ValueError:
    raise ValueError(f"grid: {field.name} takes {kind.__name__} values, got {text!r}") from None


def _text(value) -> str:
  return format(value, ".12g") if isinstance(value, float) else str(value)


def setting_name(settings: dict) -> str:
  """A setting's folder name from its values: `alpha_0.125-learner_q` ("base" if none)."""
  return "-".join(f"{k}_{_text(v)}" for k, v in settings.items()) or "base"


def settings(items) -> dict:
  """Every combination of the grid's values, {name: settings}, in the grid's order."""
  combos = [{k: v for point in points for k, v in point.items()}
            for points in itertools.product(*parse(items))]
  return {setting_name(s): s for s in combos}


def run_seed(seed: int, k: int) -> int:
  """The k-th seed of a sweep under the user's `seed`, the same for every setting."""
  return seeding.derive(seed, "sweep", k)
