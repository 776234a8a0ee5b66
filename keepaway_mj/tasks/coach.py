"""The omniscient coach: start positions and the keepaway referee."""

import numpy as np
from numba import njit

from keepaway_mj import params

COACH = params.COACH
# Unit vectors from the centre to the four corners, counter-clockwise from (-,-).
CORNERS = np.array([(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)])


class CornerStart:
  """The framework's reset: takers in one corner, one keeper in each other corner.

  Each player starts 0–3 m in from its corner along both axes; keepers beyond the
  third start near the centre.  The ball starts at rest 4 m in (along both axes)
  from a randomly chosen corner keeper's corner.  Everyone faces the centre.
  """

  def __init__(self, keepers: int, takers: int, region: float):
    self.keepers, self.takers, self.half = keepers, takers, region / 2

  def __call__(self, rng: np.random.Generator):
    """Returns positions (1 + players, 2) and headings (players,)."""
    corners = rng.permutation(4)
    taker_corner, keeper_corners = corners[0], corners[1:]
    n_corner_keepers = min(self.keepers, 3)
    keeper_corner = np.full(self.keepers, -1)
    keeper_corner[:n_corner_keepers] = keeper_corners[:n_corner_keepers]
    players = np.empty((self.keepers + self.takers, 2))
    for i, corner in enumerate(keeper_corner):
      if corner >= 0:
        players[i] = self._inward(corner, rng.uniform(0.0, COACH.start_jitter, 2))
      else:
        players[i] = rng.uniform(-COACH.centre_jitter, COACH.centre_jitter, 2)
    for j in range(self.takers):
      players[self.keepers + j] = self._inward(
          taker_corner, rng.uniform(0.0, COACH.start_jitter, 2))
    ball_keeper = rng.integers(n_corner_keepers)
    ball = self._inward(keeper_corner[ball_keeper], np.full(2, COACH.ball_inset))
    headings = np.arctan2(-players[:, 1], -players[:, 0])
    return np.vstack([ball, players]), headings

  def _inward(self, corner, inset):
    """The point `inset` metres in from `corner` along each axis."""
    return CORNERS[corner] * (self.half - inset)


@njit(cache=True)
def teams_in_range(positions, keepers, radius):
  """(any keeper, any taker) within `radius` of the ball, from (1 + players, 2) positions."""
  keeper_near, taker_near = False, False
  r2 = radius * radius
  for i in range(1, positions.shape[0]):
    dx, dy = positions[i, 0] - positions[0, 0], positions[i, 1] - positions[0, 1]
    if dx * dx + dy * dy <= r2:
      if i <= keepers:
        keeper_near = True
      else:
        taker_near = True
  return keeper_near, taker_near


class Referee:
  """The keepaway referee: ends an episode when the ball is out or taken.

  The taken counter rises in any cycle in which a taker is within the kickable
  radius of the ball, resets only in a cycle in which a keeper and no taker is,
  and holds when nobody is.  It ends the episode on reaching 4.
  """

  def __init__(self, keepers: int, region: float):
    self.keepers, self.half = keepers, region / 2
    self.taken_counter = 0

  def reset(self) -> None:
    self.taken_counter = 0

  def __call__(self, positions: np.ndarray):
    """Updates the counter from (1 + players, 2) positions; returns "out", "taken" or None."""
    ball = positions[0]
    if abs(ball[0]) >= self.half or abs(ball[1]) >= self.half:
      return "out"
    keeper_near, taker_near = teams_in_range(positions, self.keepers, params.KICKABLE_RADIUS)
    if taker_near:
      self.taken_counter += 1
    elif keeper_near:
      self.taken_counter = 0
    return "taken" if self.taken_counter >= COACH.taken_cycles else None
