"""Registries and derived seeds."""

import pytest

from keepaway_mj import seeding, tasks
from keepaway_mj.decisions.policies import POLICIES
from keepaway_mj.registry import Registry


def test_a_registry_lists_in_order_and_names_the_known_choices():
  r = Registry("thing")
  r.add("b", label="Bee", tags=("x",))(1)
  r.add("a")(2)
  assert list(r) == ["b", "a"] and r["a"] == 2 and r.label("b") == "Bee" and r.label("a") == "a"
  assert r.tagged("x") == ("b",) and "a" in r and "c" not in r
  with pytest.raises(ValueError, match="unknown thing 'c'; known: b, a"):
    r["c"]
  with pytest.raises(ValueError, match="twice"):
    r.add("a")(3)


def test_every_listing_reads_the_registries():
  from keepaway_mj import cli
  from keepaway_mj.experiments import figure7
  assert figure7.BENCHMARKS == ("hold", "random", "hand")
  assert set(POLICIES) == {"hold", "random", "hand", "hand-2005"}
  assert "keepaway_4v3" in tasks.TASKS
  subcommands = cli.parser()._subparsers._group_actions[0].choices
  assert list(subcommands) == list(cli.EXPERIMENTS)


def test_derived_seeds_are_stable_and_distinct():
  assert seeding.derive(0, "learner") == seeding.derive(0, "learner")
  seeds = {seeding.derive(s, c) for s in range(3) for c in ("learner", "policy", "greedy")}
  seeds |= {seeding.derive(0, "collect", k) for k in range(3)}
  assert len(seeds) == 12
  with pytest.raises(ValueError, match="seed"):
    seeding.derive(-1, "learner")
