"""Transfer from 3v2 to 4v3 through the inter-task mapping (Taylor, Stone & Liu 2007)."""

import numpy as np
import pytest

from keepaway_mj.decisions import state_variables
from keepaway_mj.learning import tilings, transfer
from keepaway_mj.tilecoding import values

SOURCE, TARGET = (3, 2), (4, 3)


def coders(preset="2001", memory=2 ** 20):    # room enough that no two tiles share
  return (tilings.preset(preset, *SOURCE, memory=memory),
          tilings.preset(preset, *TARGET, memory=memory))


def random_states(keepers, takers, n, rng, region=20.0):
  high = transfer.highs(keepers, takers, region)
  return rng.uniform(0.0, high, (n, len(high)))


def test_each_4v3_variable_goes_to_its_nearest_3v2_counterpart():
  names3, names4 = state_variables.names(*SOURCE), state_variables.names(*TARGET)
  mapped = {names4[i]: names3[j] for i, j in enumerate(transfer.variable_map(SOURCE, TARGET))}
  assert mapped["dist(K1,K4)"] == "dist(K1,K3)" and mapped["dist(K1,T3)"] == "dist(K1,T2)"
  assert mapped["min_ang(K4,K1,T)"] == "min_ang(K3,K1,T)" and mapped["dist(T3,C)"] == "dist(T2,C)"
  assert all(mapped[n] == n for n in names3)          # what 3v2 has maps onto itself
  assert transfer.action_map(3, 4) == [0, 1, 2, 2]
  with pytest.raises(ValueError, match="at least as large"):
    transfer.variable_map(TARGET, SOURCE)


@pytest.mark.parametrize("preset", ["2001", "2005"])
def test_a_transfer_onto_the_same_task_keeps_every_value(preset):
  rng = np.random.default_rng(0)
  coder, _ = coders(preset)
  w = rng.normal(size=(3, 3, coder.memory))
  out = transfer.transfer(w, coder, coder, SOURCE, SOURCE, transfer.highs(*SOURCE, 20.0))
  for s in random_states(*SOURCE, 50, rng):
    tiles = coder.tiles(s)
    for f in range(3):
      np.testing.assert_array_equal(values(out[f], tiles), values(w[f], tiles))


def test_a_4v3_value_sums_the_mapped_3v2_tiles_of_each_variable():
  rng = np.random.default_rng(1)
  c3, c4 = coders()
  w = np.zeros((3, 3, c3.memory))
  # Source values along dist(K1,K3) alone (variable 2, group 2): the target's groups over
  # dist(K1,K3) and dist(K1,K4) both read them, and pass to K4 reads pass to K3's.
  only = lambda x: c3.tiles(np.where(np.arange(13) == 2, x, 0.0))[2]
  for x in np.arange(0.0, 30.0, 0.5):
    w[:, :, only(x)] = rng.normal(size=(3, 3))
  out = transfer.transfer(w, c3, c4, SOURCE, TARGET, transfer.highs(*TARGET, 25.0))
  for s4 in random_states(*TARGET, 50, rng, 25.0):
    q4 = values(out[3], c4.tiles(s4))                   # the fourth forward: the third's weights
    want = w[2][:, only(s4[2])] + w[2][:, only(s4[3])]  # dist(K1,K3), dist(K1,K4) → dist(K1,K3)
    np.testing.assert_allclose(q4, want[[0, 1, 2, 2]], rtol=1e-12)


def test_tilings_that_do_not_agree_are_refused():
  c3 = tilings.preset("2001", *SOURCE, memory=4096)
  c4 = tilings.preset("2001", *TARGET, memory=4096, widths_override=[1.0] * 19)
  with pytest.raises(ValueError, match="differ"):
    transfer.transfer(np.zeros((3, 3, 4096)), c3, c4, SOURCE, TARGET,
                      transfer.highs(*TARGET, 25.0))


# --- learn --init-from: a 4v3 run started from a finished 3v2 run -------------------------

import dataclasses
import json

from keepaway_mj.experiments import learning
from keepaway_mj.play.runner import Recorder

TARGET_GAME = dict(keepers=4, takers=3, region=25.0)


@pytest.fixture(scope="module")
def source_run(tmp_path_factory):
  """A finished tiny 3v2 run (0.05 simulated hours)."""
  out = tmp_path_factory.mktemp("source")
  learning.run(learning.LearnConfig(hours=0.05, seed=1), out)
  return out


class FirstDecision(Recorder):
  """Every forward's action values at the run's first decision, before any update."""

  def __init__(self):
    self.state, self.q = None, None

  def on_decision(self, runner, decision):
    if self.state is None:
      learner = runner.team.policy
      tiles = learner.coder.tiles(decision.state)
      self.state = decision.state
      self.q = [learner.q(f, tiles) for f in range(learner.keepers)]


def test_a_4v3_run_from_a_3v2_run_starts_at_the_mapped_values(source_run, tmp_path):
  config = learning.LearnConfig(hours=0.002, seed=2, init_from=str(source_run), **TARGET_GAME)
  first = FirstDecision()
  result = learning.run(config, tmp_path, recorders=[first])
  saved = learning.load_checkpoint(source_run / "checkpoint.npz")
  source = learning.config_from_checkpoint(saved)
  want = transfer.transfer(saved["weights"], learning.tile_coder(source),
                           learning.tile_coder(config), SOURCE, TARGET,
                           transfer.highs(*TARGET, 25.0))
  tiles = learning.tile_coder(config).tiles(first.state)
  for f in range(4):
    np.testing.assert_array_equal(first.q[f], values(want[f], tiles))
  assert np.abs(np.concatenate(first.q)).max() > 0         # the source's values, not zeros
  assert json.loads((tmp_path / "config.json").read_text())["init_from"] == str(source_run)
  assert result["init_from_run_id"] == str(saved["run_id"])
  # A resume continues from the run's own checkpoint: the source is no longer read.
  (source_run / "checkpoint.npz").rename(source_run / "moved.npz")
  try:
    extended = learning.run(dataclasses.replace(config, hours=0.004), tmp_path, resume=True)
  finally:
    (source_run / "moved.npz").rename(source_run / "checkpoint.npz")
  assert extended["episodes"] > result["episodes"]
  assert extended["init_from_run_id"] == str(saved["run_id"])


def test_an_unset_init_from_leaves_old_runs_identities_unchanged():
  # The identities of these configs as keepaway-mj wrote them before init_from existed.
  old = learning.LearnConfig()
  assert learning.run_identity(old) == "a316776683d329b1"
  config = learning.LearnConfig(hours=0.05, seed=2, **TARGET_GAME)
  assert learning.run_identity(config) == "dfc419142dd6fdc3"
  written = dataclasses.asdict(config)
  del written["init_from"]                                  # a config.json of those runs
  assert learning.run_identity(learning.LearnConfig(**written)) == "dfc419142dd6fdc3"
  assert learning.run_identity(dataclasses.replace(config, init_from="x")) != "dfc419142dd6fdc3"


def test_a_missing_folder_is_refused_before_any_work(tmp_path):
  out = tmp_path / "run"
  config = learning.LearnConfig(hours=0.01, init_from=str(tmp_path / "nowhere"), **TARGET_GAME)
  with pytest.raises(ValueError, match="no such run folder"):
    learning.run(config, out)
  assert not out.exists()


def test_a_damaged_source_is_refused(tmp_path, source_run):
  damaged = tmp_path / "damaged"
  damaged.mkdir()
  (damaged / "checkpoint.npz").write_bytes((source_run / "checkpoint.npz").read_bytes()[:500])
  config = learning.LearnConfig(hours=0.01, init_from=str(damaged), **TARGET_GAME)
  with pytest.raises(ValueError, match="corrupt or truncated"):
    learning.run(config, tmp_path / "run")
  empty = tmp_path / "empty"
  empty.mkdir()
  with pytest.raises(ValueError, match="no checkpoint"):
    learning.run(dataclasses.replace(config, init_from=str(empty)), tmp_path / "run")


def test_a_source_with_other_tilings_is_refused(source_run, tmp_path):
  config = learning.LearnConfig(hours=0.01, tilings="2005", init_from=str(source_run),
                                **TARGET_GAME)
  with pytest.raises(ValueError, match="cannot start this 4v3 run"):
    learning.run(config, tmp_path)


def test_a_source_larger_than_the_target_is_refused(source_run, tmp_path):
  config = learning.LearnConfig(hours=0.01, keepers=2, takers=1, init_from=str(source_run))
  with pytest.raises(ValueError, match="at least as large"):
    learning.run(config, tmp_path)


def test_an_unfinished_source_is_refused(tmp_path):
  source = tmp_path / "source"
  with pytest.raises(KeyboardInterrupt):
    learning.run(learning.LearnConfig(hours=0.05, seed=1), source, interrupt_after=2,
                 checkpoint_every_episodes=1)
  config = learning.LearnConfig(hours=0.01, init_from=str(source), **TARGET_GAME)
  with pytest.raises(ValueError, match="unfinished"):
    learning.run(config, tmp_path / "run")
