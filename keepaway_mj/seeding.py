"""Every seed of a run or sweep, derived from the user's seed and the run's coordinates.

The user gives one seed.  The task (the coach's starts and the players' noise) is
seeded with it directly; every other random stream gets

  derive(seed, *coordinates) = SeedSequence([seed, *coordinates]).generate_state(1)[0]

where a string coordinate (a stream's name, such as "learner") counts as its CRC-32.
Distinct coordinates give statistically independent streams, the same ones on every
machine.  The coordinates in use:

  "learner"           a learner's exploration and tie-breaks
  "policy"            a benchmark policy's own choices (Random's)
  "greedy"            the task of a learning run's greedy evaluation (Figure 7)
  "sweep", k          the k-th seed of a sweep (Figure 7's too), the same for every
                      setting: common random numbers
  "collect", k        the task of policy evaluation's k-th collecting process
  "mc", "bootstrap"   policy evaluation's shuffling and its bootstrap

This is the only place a seed is derived: add a coordinate here, never an offset.
"""

import zlib

import numpy as np


def derive(seed: int, *coordinates: int | str) -> int:
  """The seed of the stream at `coordinates` under the user's `seed` (a 32-bit integer)."""
  if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
    raise ValueError(f"seed must be a non-negative integer, got {seed!r}")
  entropy = [int(seed)] + [zlib.crc32(c.encode()) if isinstance(c, str) else int(c)
                           for c in coordinates]
  return int(np.random.SeedSequence(entropy).generate_state(1)[0])
