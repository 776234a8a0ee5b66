"""GoToBall: predict the ball's path under decay and go to the earliest point reachable in time."""

import math

from numba import njit

from keepaway_mj.skills.kicking import dash_toward


@njit(cache=True)
def ball_after(ball_x, ball_y, ball_vx, ball_vy, t, c):
  """Where a free ball will be after `t` cycles."""
  travelled = c.ball_step * (1.0 - c.ball_decay ** t) / (1.0 - c.ball_decay)
  return ball_x + ball_vx * travelled, ball_y + ball_vy * travelled


@njit(cache=True)
def reach(t, v0, c):
  """Metres a full dash covers in `t` cycles, starting at speed v0 along the way.

  Each cycle ends at v ← decay·v + accel, so the speed approaches V = player_speed
  geometrically and cycle k covers V + (v_{k−1} − V)·player_step.
  """
  V = c.player_speed
  return V * t + (v0 - V) * c.player_step * (1.0 - c.player_decay ** t) / (1.0 - c.player_decay)


@njit(cache=True)
def intercept(me_x, me_y, me_vx, me_vy, ball_x, ball_y, ball_vx, ball_vy, c):
  """(t, x, y): the earliest cycle t at which the player can have the ball kickable, and where.

  The player can take the ball at t if its distance to the ball's predicted position
  is within reach(t) plus the kickable radius less 0.1 m of slack.  Past the horizon
  it returns the last predicted point.
  """
  slack = c.kickable_radius - 0.1
  x, y = ball_x, ball_y
  for t in range(c.intercept_horizon + 1):
    x, y = ball_after(ball_x, ball_y, ball_vx, ball_vy, t, c)
    dx, dy = x - me_x, y - me_y
    distance = math.sqrt(dx * dx + dy * dy)
    v0 = (me_vx * dx + me_vy * dy) / max(distance, 1e-9)
    if distance <= reach(t, v0, c) + slack:
      return t, x, y
  return c.intercept_horizon + 1, x, y


@njit(cache=True)
def go_to_ball(me_x, me_y, me_vx, me_vy, ball_x, ball_y, ball_vx, ball_vy, c):
  """The dash (x, y) toward the interception point."""
  _, x, y = intercept(me_x, me_y, me_vx, me_vy, ball_x, ball_y, ball_vx, ball_vy, c)
  return dash_toward(me_x, me_y, me_vx, me_vy, x, y, c)
