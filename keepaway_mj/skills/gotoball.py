"""GoToBall: interception by simulating the player's own turn-then-dash commands.

After the framework's `predictCommandToInterceptBall`: the ball's path is predicted
under decay; for each coming cycle t the player's own moveToPos commands toward the
ball's position at t are simulated, and the first t at which the player would have
the ball within reach is the interception.  The same search answers "who gets there
first" for every player.
"""

import math

import numpy as np
from numba import njit

from keepaway_mj.skills.movement import TURN, advance, move_to


@njit(cache=True)
def ball_after(ball_x, ball_y, ball_vx, ball_vy, t, c):
  """Where a free ball will be after `t` cycles (its stored velocity moves it, then decays)."""
  travelled = (1.0 - c.ball_decay ** t) / (1.0 - c.ball_decay)
  return ball_x + ball_vx * travelled, ball_y + ball_vy * travelled


@njit(cache=True)
def reach_radius(c):
  """Centre distance at which the ball counts as reached: kickable, with a margin for noise."""
  return c.kickable_radius - 0.1 * c.kickable_margin


@njit(cache=True)
def cycles_to(x, y, vx, vy, heading, tx, ty, limit, c, scratch):
  """Cycles the player needs to bring (tx, ty) within reach by its own commands; `limit` + 1 if
  it needs more than `limit`.

  The turns are simulated with moveToPos's own rule; once it would dash, the rest is a
  straight dash along the body, whose distance after m cycles is summed directly.
  """
  reach = reach_radius(c)
  n = 0
  while True:
    if (tx - x) ** 2 + (ty - y) ** 2 <= reach * reach:
      return n
    if n >= limit:
      return limit + 1
    move_to(x, y, vx, vy, heading, tx, ty, True, c, scratch)
    if scratch[0] != TURN:
      break
    x, y, vx, vy, heading = advance(x, y, vx, vy, heading, scratch, c)
    n += 1
  # Dashing along the body (backward if the point is behind): how far must it go?
  ux, uy = math.cos(heading), math.sin(heading)
  ahead = (tx - x) * ux + (ty - y) * uy
  side = abs((tx - x) * uy - (ty - y) * ux)
  need = abs(ahead) - math.sqrt(max(reach * reach - side * side, 0.0))
  sign = 1.0 if ahead >= 0.0 else -1.0
  v = sign * (vx * ux + vy * uy)
  covered = 0.0
  while n < limit:
    v = min(v + c.dash_accel_full, c.player_speed_max)
    covered += v
    v *= c.player_decay
    n += 1
    if covered >= need:
      return n
  return limit + 1


@njit(cache=True)
def intercept(me_x, me_y, me_vx, me_vy, heading, ball_x, ball_y, ball_vx, ball_vy, c,
              horizon=-1):
  """(t, x, y): the earliest cycle t at which the player can have the ball, and where.

  Searches t = 0 .. horizon (default intercept_horizon); returns horizon + 1 and the
  ball's position then if the player cannot make it in time.
  """
  if horizon < 0:
    horizon = c.intercept_horizon
  scratch = np.zeros(4)
  reach = reach_radius(c)
  x, y = ball_x, ball_y
  fade = 1.0
  for t in range(horizon + 1):
    travelled = (1.0 - fade) / (1.0 - c.ball_decay)
    x, y = ball_x + ball_vx * travelled, ball_y + ball_vy * travelled
    # No player covers more than speed_max a cycle: skip what is out of reach outright.
    gap = math.sqrt((x - me_x) ** 2 + (y - me_y) ** 2) - reach
    if gap <= t * c.player_speed_max and cycles_to(me_x, me_y, me_vx, me_vy, heading, x, y, t,
                                                   c, scratch) <= t:
      return t, x, y
    fade *= c.ball_decay
  return horizon + 1, x, y


@njit(cache=True)
def go_to_ball(me_x, me_y, me_vx, me_vy, heading, ball_x, ball_y, ball_vx, ball_vy, c, out):
  """Fills `out` with the command toward the interception point; returns the cycles it needs."""
  t, x, y = intercept(me_x, me_y, me_vx, me_vy, heading, ball_x, ball_y, ball_vx, ball_vy, c)
  move_to(me_x, me_y, me_vx, me_vy, heading, x, y, True, c, out)
  return t
