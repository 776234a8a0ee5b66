"""The benchmark experiment: ordering, output schema, histograms, .kwy logs and the CLI."""

import dataclasses
import json
import subprocess
import sys

import numpy as np
import pytest

from keepaway_mj import params
from keepaway_mj.decisions import pass_evaluation
from keepaway_mj.decisions.pass_evaluation import PassEvaluator
from keepaway_mj.decisions.policies import POLICIES
from keepaway_mj.experiments import benchmarks
from keepaway_mj.play.game import Game


@pytest.fixture(scope="module")
def results(tmp_path_factory):
  out = tmp_path_factory.mktemp("bench")
  return out, benchmarks.run(benchmarks.BenchmarksConfig(episodes=60, seed=3, out=str(out)))


def test_hand_coded_beats_random_beats_hold(results):
  # Seed 3, 60 episodes: hold 2.87 ± 0.20 s, random 5.32 ± 0.41 s, hand 9.19 ± 1.74 s,
  # hand-2005 13.87 ± 2.07 s: the 95% intervals are apart, as in the server.
  _, r = results

  def apart(better, worse):
    return r[better]["mean_s"] - r[better]["ci95_s"] > r[worse]["mean_s"] + r[worse]["ci95_s"]

  assert apart("hand", "random") and apart("random", "hold")
  assert apart("hand-2005", "random")


def test_always_hold_never_live_locks_with_full_vision():
  """With exact vision the ±45° HoldBall live-locked until the takers believed a ball the holder
  can kick at rest ("opp has it"): 34 of 40 episodes then reached a 60 s cap.  Now every one of
  100 episodes (seed 1) ends taken or out, the longest after 64 cycles, 2.90 s on average."""
  ends = benchmarks.evaluate("hold", 100, 1, Game(vision="full", time_limit=60))
  assert all(e.reason in ("taken", "out") for e in ends)
  assert max(e.end_cycle - e.start_cycle for e in ends) < 200
  assert 2.5 < benchmarks.summarize(ends)["mean_s"] < 5.0


def test_json_schema(results):
  out, r = results
  data = json.loads((out / "benchmarks.json").read_text())
  assert list(data) == list(POLICIES)
  for name, entry in data.items():
    for key in ("mean_s", "ci95_s", "median_s", "episodes", "taken_fraction", "durations_s"):
      assert key in entry, (name, key)
    d = np.array(entry["durations_s"])
    assert entry["episodes"] == len(d) == 60
    assert entry["mean_s"] == pytest.approx(d.mean(), abs=0.051)
    assert entry["median_s"] == pytest.approx(np.median(d), abs=0.051)
    assert 0.0 <= entry["taken_fraction"] <= 1.0
    assert entry["taken_fraction"] + entry["out_fraction"] == pytest.approx(1.0)
  assert json.loads((out / "config.json").read_text())["episodes"] == 60


def test_histogram_file(results):
  out, _ = results
  png = (out / "histograms.png").read_bytes()
  assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 20000


def test_kwy_logs_list_every_episode(results):
  out, r = results
  lines = [l for l in (out / "hand.kwy").read_text().splitlines() if not l.startswith("#")]
  assert len(lines) == 60
  previous_end = 0
  for i, line in enumerate(lines):
    episode, start, end, duration, reason = line.split()
    assert int(episode) == i and int(start) == previous_end
    assert float(duration) == pytest.approx((int(end) - int(start)) / 10)
    assert reason in ("taken", "out")
    previous_end = int(end)


def test_same_seed_same_results(tmp_path):
  a = benchmarks.summarize(benchmarks.evaluate("random", 5, seed=1))
  b = benchmarks.summarize(benchmarks.evaluate("random", 5, seed=1))
  assert a == b


def test_shipped_pass_evaluator_loads_and_beats_guessing():
  e = PassEvaluator.load()
  assert e.meta["test_accuracy"] > e.meta["test_majority_accuracy"]


def test_shipped_pass_evaluator_was_trained_on_the_physics_in_params():
  changes = pass_evaluation.physics_changes(PassEvaluator.load().meta.get("physics"))
  assert not changes, ("the shipped pass evaluator was trained on other physics; retrain it with "
                       "python scripts/train_pass_evaluator.py:\n" + "\n".join(changes))


def test_a_change_to_the_physics_is_named(monkeypatch):
  recorded = pass_evaluation.physics()
  decay = params.BALL.decay + 0.01
  monkeypatch.setattr(params, "BALL", dataclasses.replace(params.BALL, decay=decay))
  assert pass_evaluation.physics_changes(recorded) == [
      f"ball.decay: trained on {recorded['ball']['decay']!r}, now {decay!r}"]
  assert pass_evaluation.physics_changes(None) and pass_evaluation.physics_changes({})


def test_a_corrupt_pass_evaluator_is_a_clear_error(tmp_path):
  bad = tmp_path / "bad.json"
  bad.write_text("{not json")
  with pytest.raises(ValueError, match="unreadable"):
    PassEvaluator.load(bad)
  with pytest.raises(ValueError, match="no pass evaluator"):
    PassEvaluator.load(tmp_path / "missing.json")


def test_cli_rejects_bad_flags(tmp_path):
  for flags, word in ((["--episodes", "0"], "positive"), (["--keepers", "1"], "keepers"),
                      (["--vision", "x"], "invalid choice")):
    run = subprocess.run([sys.executable, "train.py", "benchmarks", "--out", str(tmp_path), *flags],
                         capture_output=True, text=True)
    assert run.returncode == 2 and word in run.stderr, run.stderr
  assert not (tmp_path / "benchmarks.json").exists()


# The real server's quantised vision, every default-harness run of 2026-12-24 pooled (build
# 922b3eef376644bd; docs/results/server.md, 0.8.0): mean and 95% interval half-width, s.
SERVER_QUANTISED = {"hold": (2.969, 0.037, 3300), "random": (5.345, 0.062, 3200)}


@pytest.mark.parametrize("policy", sorted(SERVER_QUANTISED))
def test_quantised_play_lies_within_the_servers_pooled_interval(policy):
  """Ours over 4 seeds of 2,000 episodes (deterministic): Always Hold 2.982 s and Random 5.344 s
  (0.8.0), inside the server's pooled intervals; 0.7.0, a see clock per player, gave 2.905 and
  5.175 s, Random 3% short and outside."""
  game = Game(vision="quantised")
  durations = [e.duration_s for seed in range(4)
               for e in benchmarks.evaluate(policy, 2000, seed, game)]
  mean, half, _ = SERVER_QUANTISED[policy]
  assert abs(np.mean(durations) - mean) <= half, (policy, np.mean(durations), mean, half)
