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
