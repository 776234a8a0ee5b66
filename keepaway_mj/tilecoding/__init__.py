"""Hashed tile coding (CMAC), reusable outside keepaway: numpy and numba only.

A `TileCoder` maps a state vector to one active tile per tiling.  Tilings come in
groups; each group covers a subset of the variables (a hyperplanar slice), with its
own tile widths and number of tilings, offset from each other.

Hashing.  A tile is named by the integers (group, tiling, cell along each of the
group's variables).  They are mixed with the splitmix64 finaliser into one 64-bit
number and reduced modulo the memory size M.  The hash depends only on those
integers, so it is the same in every process.  Collisions are not detected: two
tiles that land on the same index share one weight, as in Sutton's tiles3 without
a collision table.  With D distinct tiles in M slots, a random hash leaves
M·(1 − (1 − 1/M)^D) slots used; `tests/test_tilecoding.py` checks ours does too.

Offsets.  Tiling t of a group with n tilings is displaced by t·(2d + 1)/n of a tile
width along the group's d-th variable (tiles3's asymmetric displacement), so a
state's tilings straddle it evenly.

Weights are plain arrays the caller owns: `values(weights, tiles)` reads a linear
approximator at a state's active tiles, `update(weights, tiles, delta)` adds delta
to each (repeated indices count twice, as `np.add.at` does).
"""

from keepaway_mj.tilecoding.tiles import (DEFAULT_MEMORY, Group, TileCoder, tiles_into, update,
                                          values)

__all__ = ["DEFAULT_MEMORY", "Group", "TileCoder", "tiles_into", "update", "values"]
