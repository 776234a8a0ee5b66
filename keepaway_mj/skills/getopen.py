"""GetOpen: move to the least congested grid point that a pass can reach unblocked.

Candidates are a getopen_grid × getopen_grid grid over the central getopen_span of the
region.  A point counts only if no taker lies in the cone from the expected pass origin to
it (perpendicular distance under pass_cone × the along-line distance, and between the two);
among those the lowest sum of 1/distance to every other player wins.  If none counts: the
centre.  The player runs there with moveToPos and, once within getopen_face_range, turns to
face the ball.
"""

import math

from keepaway_mj.kernels import kernel
from keepaway_mj.skills.movement import move_to, turn_toward

# Guards, not tuning: a pass shorter than this has no cone, and a player nearer a point
# than this counts as this near (no division by zero).
NO_LENGTH, NEAREST = 1e-9, 0.1


@kernel
def pass_blocked(origin_x, origin_y, x, y, pos, takers_from, c):
  """Whether any taker (objects takers_from..) stands in the pass cone from origin to (x, y)."""
  dx, dy = x - origin_x, y - origin_y
  length = math.sqrt(dx * dx + dy * dy)
  if length < NO_LENGTH:
    return False
  ux, uy = dx / length, dy / length
  for j in range(takers_from, pos.shape[0]):
    tx, ty = pos[j, 0] - origin_x, pos[j, 1] - origin_y
    along = tx * ux + ty * uy
    if 0.0 < along < length and abs(tx * uy - ty * ux) < c.pass_cone * along:
      return True
  return False


@kernel
def congestion(x, y, pos, me):
  """Sum over every player but `me` (an object index) of 1/distance to (x, y)."""
  total = 0.0
  for j in range(1, pos.shape[0]):
    if j != me:
      total += 1.0 / max(math.sqrt((pos[j, 0] - x) ** 2 + (pos[j, 1] - y) ** 2), NEAREST)
  return total


@kernel
def get_open(me, pos, origin_x, origin_y, takers_from, c):
  """The point (x, y) player object `me` should get open at, given the expected pass origin."""
  best_x, best_y, best = 0.0, 0.0, math.inf
  n = c.getopen_grid
  for a in range(n):
    for b in range(n):
      x = -c.getopen_half_span + 2.0 * c.getopen_half_span * a / (n - 1)
      y = -c.getopen_half_span + 2.0 * c.getopen_half_span * b / (n - 1)
      if pass_blocked(origin_x, origin_y, x, y, pos, takers_from, c):
        continue
      score = congestion(x, y, pos, me)
      if score < best:
        best_x, best_y, best = x, y, score
  return best_x, best_y


@kernel
def get_open_command(me, pos, vel, heading, origin_x, origin_y, takers_from, c, out):
  """Fills `out` with this cycle's GetOpen command for player object `me`."""
  x, y = get_open(me, pos, origin_x, origin_y, takers_from, c)
  mx, my, mvx, mvy = pos[me, 0], pos[me, 1], vel[me, 0], vel[me, 1]
  if (x - mx) ** 2 + (y - my) ** 2 > c.getopen_face_range ** 2:
    move_to(mx, my, mvx, mvy, heading, x, y, False, c, out)
    return
  # turnBodyToPoint(ball), every cycle: the framework turns however small the angle.
  face = math.atan2(pos[0, 1] - my - mvy, pos[0, 0] - mx - mvx)
  turn_toward(heading, face, math.sqrt(mvx * mvx + mvy * mvy), c, out)
