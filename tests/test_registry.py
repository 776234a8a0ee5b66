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
  # Figure 7 draws what is tagged for it, the paper's three benchmarks among them.
  assert figure7.BENCHMARKS == POLICIES.tagged("figure7")
  assert {"hold", "random", "hand"} <= set(figure7.BENCHMARKS)
  assert "keepaway_4v3" in tasks.TASKS
  subcommands = cli.parser()._subparsers._group_actions[0].choices
  assert list(subcommands) == list(cli.EXPERIMENTS)
  # Every flag that picks a policy, a taker strategy, a learner or a vision offers the
  # whole registry, so a new entry needs no edit here or in the CLI.  (conformance offers
  # what the real server's players can play, a subset it checks itself.)
  from keepaway_mj.learning import LEARNERS
  from keepaway_mj.skills.taker import TAKERS
  from keepaway_mj.tasks.vision import VISIONS
  registries = {"policy": POLICIES, "takers_strategy": TAKERS, "learner": LEARNERS,
                "vision": VISIONS}
  offered = {dest: 0 for dest in registries}
  for name, sub in subcommands.items():
    for a in sub._actions if name != "conformance" else ():
      if a.dest in registries:
        assert list(a.choices) == list(registries[a.dest]), (sub.prog, a.dest)
        offered[a.dest] += 1
  assert all(offered.values()), offered


def test_derived_seeds_are_stable_and_distinct():
  assert seeding.derive(0, "learner") == seeding.derive(0, "learner")
  seeds = {seeding.derive(s, c) for s in range(3) for c in ("learner", "policy", "greedy")}
  seeds |= {seeding.derive(0, "collect", k) for k in range(3)}
  assert len(seeds) == 12
  with pytest.raises(ValueError, match="seed"):
    seeding.derive(-1, "learner")


def test_a_policy_added_in_one_place_is_offered_and_evaluated_everywhere(monkeypatch, tmp_path):
  # docs/ARCHITECTURE.md: adding a decision policy is one registration in policies.py.
  from keepaway_mj import cli
  from keepaway_mj.decisions import policies
  from keepaway_mj.experiments import benchmarks

  monkeypatch.setattr(POLICIES, "_entries", dict(POLICIES._entries))   # undone after the test

  @POLICIES.add("pass-first", label="Always pass to the nearest")
  class PassFirst(policies.Hold):
    def decide(self, state, forward, cycle):
      return 1

  demo = cli.parser()._subparsers._group_actions[0].choices["demo"]
  assert "pass-first" in next(a for a in demo._actions if a.dest == "policy").choices
  results = benchmarks.run(benchmarks.BenchmarksConfig(episodes=3, out=str(tmp_path)))
  assert list(results) == list(POLICIES) and list(results)[-1] == "pass-first"
  # Passing at once is not holding: it plays another game than Always Hold.
  assert results["pass-first"]["durations_s"] != results["hold"]["durations_s"]
