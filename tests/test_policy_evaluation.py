"""Section 5: returns, the coach's records, MC and TD(0) on a known chain, and a small run."""

import json

import numpy as np
import pytest

from keepaway_mj import tasks
from keepaway_mj.decisions import policies
from keepaway_mj.decisions.policy_space import Team
from keepaway_mj.decisions.state_variables import state_variables
from keepaway_mj.experiments import policy_evaluation as pe
from keepaway_mj.play.recorders import Durations
from keepaway_mj.play.runner import Recorder, Runner
from keepaway_mj.learning.value import ValueFunction
from keepaway_mj.tilecoding import Group, TileCoder


def test_returns_on_a_hand_made_episode():
  np.testing.assert_allclose(pe.attach_returns([0, 3, 9], 10, 0.9),
                             [-0.9 ** 9, -0.9 ** 6, -1.0], rtol=0, atol=0)


class Beliefs(Recorder):
  def __init__(self):
    self.pairs = []

  def on_decision(self, runner, decision):
    truth, _ = state_variables(runner.env.physics.positions(), decision.forward + 1, 3)
    self.pairs.append((decision.state.copy(), truth))


def test_records_are_the_coachs_true_state_and_returns_follow_each_episode():
  env = tasks.load("keepaway_3v2_limited", seed=4)
  records, beliefs, durations = pe.DecisionRecords(0.9), Beliefs(), Durations()
  Runner(env, Team(3, 2, 20.0, policies.make("hand", 3, 2)),
         [beliefs, records, durations]).run(8)
  data = records.arrays()
  assert len(data["returns"]) == len(beliefs.pairs) > 50
  truth = np.array([t for _, t in beliefs.pairs])
  belief = np.array([b for b, _ in beliefs.pairs])
  np.testing.assert_array_equal(data["states"], truth)
  assert np.abs(belief - truth).max() > 0.05       # the forwards' own view is not what is stored
  for end in durations.ends:
    mine = data["episode"] == end.episode
    np.testing.assert_allclose(data["returns"][mine],
                               -(0.9 ** (end.cycles - data["cycle"][mine] - 1)))
    assert np.all(np.diff(data["cycle"][mine]) > 0)


def chain(episodes=300, length=10, gamma=0.9):
  """A deterministic chain: state x = t at cycle t, −1 at the end after `length` cycles."""
  x = np.tile(np.arange(length, dtype=float), episodes)[:, None] + 0.5
  cycles = np.tile(np.arange(length), episodes)
  episode = np.repeat(np.arange(episodes), length)
  returns = pe.attach_returns(cycles, length, gamma)
  truth = -(gamma ** (length - np.arange(length) - 1.0))
  return x, cycles, episode, returns, truth


def test_monte_carlo_and_td0_converge_on_a_chain_with_known_values():
  x, cycles, episode, returns, truth = chain()
  coder = TileCoder([Group((0,), (1.0,), 1)], 1, memory=4096)
  states = np.arange(10, dtype=float)[:, None] + 0.5
  mc = ValueFunction(coder).fit_mc(x, returns, alpha=0.2, passes=3)
  np.testing.assert_allclose(mc.predict(states), truth, atol=0.01)
  td = ValueFunction(coder).fit_td(x, returns, cycles, episode, 0.9, alpha=0.2, passes=5)
  np.testing.assert_allclose(td.predict(states), truth, atol=0.02)
  # Untrained, both would be 0: the check is not vacuous.
  assert np.abs(truth).min() > 0.38


def test_td0_discounts_by_the_cycles_between_decision_steps():
  # Decisions only at cycles 0, 4 and 9 of a 10-cycle episode.
  keep = np.isin(np.tile(np.arange(10), 300), [0, 4, 9])
  x, cycles, episode, returns, truth = (a[keep] if np.ndim(a) and len(a) == 3000 else a
                                        for a in chain())
  coder = TileCoder([Group((0,), (1.0,), 1)], 1, memory=4096)
  td = ValueFunction(coder).fit_td(x, returns, cycles, episode, 0.9, alpha=0.2, passes=5)
  np.testing.assert_allclose(td.predict(np.array([[0.5], [4.5], [9.5]])), truth[[0, 4, 9]],
                             atol=0.02)


@pytest.fixture(scope="module")
def small(tmp_path_factory):
  out = tmp_path_factory.mktemp("pe")
  config = pe.EvalConfig(decision_steps=8000, test_steps=2000, processes=2, out=str(out))
  return out, pe.run(config)


def test_a_small_run_writes_everything_and_beats_the_constant(small):
  out, summary = small
  for name in ("dataset.npz", "table.csv", "summary.json", "figure5.png"):
    assert (out / name).exists(), name
  saved = json.loads((out / "summary.json").read_text())
  for key in ("constant_std", "mc_std", "td_std", "mc_reduction_pct", "td_reduction_pct",
              "mc_vs_td_p", "decision_steps"):
    assert key in saved, key
  assert saved["mc_std"] < saved["constant_std"] and saved["td_std"] < saved["constant_std"]
  assert 0 <= saved["mc_vs_td_p"] <= 1
  data = pe.load_dataset(out / "dataset.npz")
  assert len(data["returns"]) == saved["decision_steps"] >= 8000
  assert saved["test_steps"] + saved["train_steps"] == saved["decision_steps"]
  lines = (out / "table.csv").read_text().splitlines()
  assert lines[0] == "method,tilings,std_of_error,reduction_pct" and len(lines) == 6


def test_the_test_part_is_whole_episodes(small):
  out, _ = small
  data = pe.load_dataset(out / "dataset.npz")
  train, test = pe.split(data, 2000)
  assert not set(train["episode"]) & set(test["episode"])


def test_a_corrupt_dataset_is_a_clear_error(tmp_path):
  bad = tmp_path / "dataset.npz"
  bad.write_bytes(b"\x00" * 100)
  with pytest.raises(ValueError, match="unreadable"):
    pe.load_dataset(bad)


@pytest.mark.parametrize("kwargs,word", [({"decision_steps": 10}, "decision_steps"),
                                         ({"test_steps": 0}, "test_steps"),
                                         ({"gamma": 0}, "gamma"), ({"alpha_mc": 2}, "alpha_mc")])
def test_bad_settings_are_rejected(kwargs, word):
  with pytest.raises(ValueError, match=word):
    pe.EvalConfig(**kwargs).check()
