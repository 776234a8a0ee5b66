"""The omniscient coach: the start of an episode and the keepaway referee (`KeepawayRef`)."""

import numpy as np

from keepaway_mj import params
from keepaway_mj.kernels import kernel

COACH = params.COACH
# Unit vectors from the centre to the corners the keepers rotate through, then the takers'.
KEEPER_CORNERS = np.array([(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0)])
TAKER_CORNER = np.array((-1.0, 1.0))


class CornerStart:
  """The referee's reset, scaled by region / 20 m.

  Keepers take the corners (−,−), (+,−), (+,+) in turn from a random first corner,
  each 0–3 m inward along both axes; a keeper whose turn falls past the third corner
  starts within ±1 m of the centre.  Every taker starts 0–3 m in from (−,+).  The
  ball starts at rest 4 m in from (−,−) along both axes.  Players keep the headings
  and necks they had: the coach only places them.
  """

  def __init__(self, keepers: int, takers: int, region: float):
    self.keepers, self.takers, self.half = keepers, takers, region / 2
    self.scale = region / COACH.region

  def __call__(self, rng: np.random.Generator) -> np.ndarray:
    """Returns the positions (1 + players, 2) of the ball and every player."""
    keepers = self.keepers
    positions = np.empty((1 + keepers + self.takers, 2))
    positions[0] = KEEPER_CORNERS[0] * (self.half - COACH.ball_inset * self.scale)
    turn = int(rng.integers(keepers))
    # Two draws a player, in order, all at once: `uniform(low, high)` is low + (high −
    # low)·random(), so these are the very numbers a `uniform` call per player gives.
    u = rng.random((keepers + self.takers, 2))
    inward = self.half - COACH.start_jitter * self.scale * u     # 0–3 m (scaled) in
    for i in range(keepers):
      if turn < len(KEEPER_CORNERS):
        positions[1 + i] = KEEPER_CORNERS[turn] * inward[i]
      else:
        positions[1 + i] = (-1.0 + 2.0 * u[i]) * COACH.centre_jitter * self.scale
      turn = (turn + 1) % keepers
    positions[1 + keepers:] = TAKER_CORNER * inward[keepers:]
    return positions


@kernel
def teams_in_range(positions, keepers, radius):
  """(any keeper, any taker) strictly within `radius` of the ball, from (1 + players, 2) positions."""
  keeper_near, taker_near = False, False
  r2 = radius * radius
  for i in range(1, positions.shape[0]):
    dx, dy = positions[i, 0] - positions[0, 0], positions[i, 1] - positions[0, 1]
    if dx * dx + dy * dy < r2:
      if i <= keepers:
        keeper_near = True
      else:
        taker_near = True
  return keeper_near, taker_near


NOT_ENDED, OUT, TAKEN = 0, 1, 2
END_REASONS = (None, "out", "taken")


@kernel
def judge(positions, keepers, half, radius, taken_cycles, counter):
  """`Referee`'s call on this cycle's positions, with its taken counter in `counter[0]`;
  returns NOT_ENDED, OUT or TAKEN."""
  if abs(positions[0, 0]) >= half or abs(positions[0, 1]) >= half:
    return OUT
  if counter[0] >= taken_cycles:
    return TAKEN
  keeper_near, taker_near = teams_in_range(positions, keepers, radius)
  if taker_near:
    counter[0] += 1
  elif keeper_near:
    counter[0] = 0
  return NOT_ENDED


class Referee:
  """The keepaway referee: ends an episode when the ball is out or taken.

  Each cycle, after everything has moved: the ball out of the region ends the
  episode; else a taken counter that has reached 4 ends it; else the counter rises if
  any taker is within the kickable radius of the ball, resets to 0 if only keepers
  are, and holds if nobody is.  So a taken episode ends in the cycle after the
  counter reaches 4, as in `KeepawayRef::analyse`.  The task calls `judge` on its
  numbers inside the kernel that ends each cycle.
  """

  def __init__(self, keepers: int, region: float):
    self.keepers, self.half = keepers, region / 2
    self.radius, self.taken_cycles = params.KICKABLE_RADIUS, COACH.taken_cycles
    self.counter = np.zeros(1, np.int64)      # an array, so that a kernel can count

  @property
  def taken_counter(self) -> int:
    return int(self.counter[0])

  @taken_counter.setter
  def taken_counter(self, value: int) -> None:
    self.counter[0] = value

  def reset(self) -> None:
    self.counter[0] = 0
