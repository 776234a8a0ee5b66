"""The takers: both go to the ball; the one on the ball holds it; the other does not fight for it."""

import math

from numba import njit

from keepaway_mj.skills import FIND_BALL, GOTOBALL, HOLD, STAND_OFF
from keepaway_mj.skills.gotoball import go_to_ball
from keepaway_mj.skills.holdball import hold_ball
from keepaway_mj.skills.kicking import dash_to_stop, dash_toward

STAND_OFF_DISTANCE = 2.0      # m a taker keeps from the ball a teammate holds


@njit(cache=True)
def nearest(pos, x, y, first, last):
  """Object index in [first, last) nearest to (x, y)."""
  best, best_d = first, math.inf
  for j in range(first, last):
    d = (pos[j, 0] - x) ** 2 + (pos[j, 1] - y) ** 2
    if d < best_d:
      best, best_d = j, d
  return best


@njit(cache=True)
def taker_command(me, pos, vel, ball_conf, heading, keepers, c, out):
  """Fills `out` with taker object `me`'s [dash, kick] from its beliefs; returns its skill.

  A taker holds the ball when it is the taker nearest to it among those with it
  kickable; another taker with the ball kickable stands off 2 m away.  A taker that
  has lost the ball stops and looks for it.
  """
  if ball_conf < c.lost_confidence:
    out[0], out[1] = dash_to_stop(vel[me, 0], vel[me, 1], c)
    return FIND_BALL
  bx, by = pos[0, 0], pos[0, 1]
  mx, my = pos[me, 0], pos[me, 1]
  takers_from = keepers + 1
  r2 = c.kickable_radius ** 2
  my_d = (mx - bx) ** 2 + (my - by) ** 2
  teammate_on_ball = False
  for j in range(takers_from, pos.shape[0]):
    d = (pos[j, 0] - bx) ** 2 + (pos[j, 1] - by) ** 2
    if j != me and d <= r2 and (d < my_d or (d == my_d and j < me)):
      teammate_on_ball = True
  if teammate_on_ball:
    dx, dy = mx - bx, my - by
    d = max(math.sqrt(dx * dx + dy * dy), 1e-9)
    if d < STAND_OFF_DISTANCE:
      out[0], out[1] = dash_toward(mx, my, vel[me, 0], vel[me, 1], bx + dx / d * STAND_OFF_DISTANCE,
                                   by + dy / d * STAND_OFF_DISTANCE, c)
    else:
      out[0], out[1] = dash_to_stop(vel[me, 0], vel[me, 1], c)
    return STAND_OFF
  if my_d <= r2:
    opponent = nearest(pos, mx, my, 1, takers_from)
    out[0], out[1] = dash_to_stop(vel[me, 0], vel[me, 1], c)
    out[2], out[3] = hold_ball(mx, my, vel[me, 0], vel[me, 1], heading, bx, by, vel[0, 0],
                               vel[0, 1], pos[opponent, 0], pos[opponent, 1], c)
    return HOLD
  out[0], out[1] = go_to_ball(mx, my, vel[me, 0], vel[me, 1], bx, by, vel[0, 0], vel[0, 1], c)
  return GOTOBALL
