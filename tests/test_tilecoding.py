"""The hashed tile coder: one tile per tiling, sharing, offsets, range, determinism, collisions."""

import subprocess
import sys

import numpy as np
import pytest

from keepaway_mj.learning import tilings
from keepaway_mj.tilecoding import Group, TileCoder, update, values


def test_exactly_one_active_tile_per_tiling_and_tilings_never_share_tiles():
  coder = TileCoder([Group((0,), (1.0,), 8), Group((0, 1), (2.0, 3.0), 4)], 2, memory=2 ** 40)
  x = np.random.default_rng(0).uniform(-20, 20, (3000, 2))
  t = coder.tiles_batch(x)
  assert t.shape == (3000, 12)
  by_tiling = [set(t[:, k]) for k in range(12)]
  for a in range(12):
    for b in range(a + 1, 12):
      assert not by_tiling[a] & by_tiling[b]        # each tiling has tiles of its own


def test_states_in_the_same_cell_of_every_tiling_share_all_features():
  coder = TileCoder([Group((0,), (1.0,), 4)], 1, memory=2 ** 40)
  # Offsets are multiples of 1/4, so [0.25, 0.5) lies inside one tile of every tiling.
  np.testing.assert_array_equal(coder.tiles([0.26]), coder.tiles([0.49]))
  assert (coder.tiles([0.49]) != coder.tiles([0.51])).sum() == 1       # one boundary crossed


@pytest.mark.parametrize("gap", [0.1, 0.3, 0.6, 0.9, 1.2])
def test_overlap_falls_with_distance_as_the_offsets_predict(gap):
  coder = TileCoder([Group((0,), (1.0,), 32)], 1, memory=2 ** 40)
  x = np.random.default_rng(1).uniform(-10, 10, (2000, 1))
  shared = (coder.tiles_batch(x) == coder.tiles_batch(x + gap)).mean()
  assert shared == pytest.approx(max(0.0, 1.0 - gap), abs=0.02)


def test_two_dimensional_offsets_are_asymmetric():
  # Along the second variable the displacement is 3/n per tiling, not 1/n.
  coder = TileCoder([Group((0, 1), (1.0, 1.0), 4)], 2, memory=2 ** 40)
  x = np.random.default_rng(2).uniform(-10, 10, (4000, 2))
  shared_x = (coder.tiles_batch(x) == coder.tiles_batch(x + [0.25, 0.0])).mean()
  shared_y = (coder.tiles_batch(x) == coder.tiles_batch(x + [0.0, 0.25])).mean()
  assert shared_x == pytest.approx(0.75, abs=0.03)
  assert shared_y == pytest.approx(0.75, abs=0.03)


def test_indices_stay_in_range():
  coder = tilings.preset("2005", memory=1000)
  x = np.random.default_rng(3).uniform(-1e4, 1e4, (500, 13))
  t = coder.tiles_batch(x)
  assert t.min() >= 0 and t.max() < 1000


def test_the_same_indices_in_another_process():
  x = np.random.default_rng(4).uniform(0, 30, (20, 13))
  here = tilings.preset("2005").tiles_batch(x)
  code = ("import numpy as np; from keepaway_mj.learning import tilings; "
          f"x = np.random.default_rng(4).uniform(0, 30, (20, 13)); "
          "print(tilings.preset('2005').tiles_batch(x).tobytes().hex())")
  there = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.strip()
  assert there == here.tobytes().hex()


def test_collision_rate_is_what_a_random_hash_predicts():
  memory, distinct = 4096, 3000
  coder = TileCoder([Group((0,), (1.0,), 1)], 1, memory=memory)
  used = len(set(coder.tiles_batch(np.arange(distinct, dtype=float)[:, None] + 0.5).ravel()))
  expected = memory * (1 - (1 - 1 / memory) ** distinct)
  assert used == pytest.approx(expected, rel=0.03)


def test_values_and_updates_count_repeated_tiles_twice():
  w = np.zeros((2, 8))
  tiles = np.array([3, 3, 5])
  update(w[1], tiles, 0.5)
  np.testing.assert_array_equal(w[1], [0, 0, 0, 1.0, 0, 0.5, 0, 0])
  reference = np.zeros(8)
  np.add.at(reference, tiles, 0.5)
  np.testing.assert_array_equal(w[1], reference)
  np.testing.assert_allclose(values(w, tiles), [0.0, 2.5])


def test_presets():
  assert tilings.preset("2001").n_tiles == 14
  assert tilings.preset("2005").n_tiles == 13 * 32
  assert tilings.widths(3, 2) == [2, 2, 3, 2, 3, 2, 3, 3, 3, 4, 4, 10, 10]
  assert tilings.preset("2001", 4, 3).n_variables == 19
  assert tilings.preset("2005", tilings=8).n_tiles == 13 * 8
  with pytest.raises(ValueError, match="preset"):
    tilings.preset("1999")
  with pytest.raises(ValueError, match="widths"):
    tilings.preset("2001", widths_override=[1.0] * 5)


@pytest.mark.parametrize("kwargs,word", [({"variables": (0,), "widths": (0.0,), "tilings": 2}, "positive"),
                                         ({"variables": (0, 1), "widths": (1.0,), "tilings": 2}, "width"),
                                         ({"variables": (0,), "widths": (1.0,), "tilings": 0}, "tiling")])
def test_bad_groups_are_rejected(kwargs, word):
  with pytest.raises(ValueError, match=word):
    Group(**kwargs)


def test_bad_states_are_rejected():
  coder = TileCoder([Group((0,), (1.0,), 2)], 1)
  with pytest.raises(ValueError, match="shape"):
    coder.tiles([1.0, 2.0])
  with pytest.raises(ValueError, match="out of range"):
    TileCoder([Group((3,), (1.0,), 2)], 1)
