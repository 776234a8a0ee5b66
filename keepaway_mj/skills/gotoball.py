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
def intercept(me_x, me_y, me_vx, me_vy, ball_x, ball_y, ball_vx, ball_vy, c, horizon=-1):
  """(t, x, y): the earliest cycle t at which the player can have the ball kickable, and where.

  The player can take the ball at t if its distance to the ball's predicted position
  is within reach(t) plus the kickable radius less 0.1 m of slack.  A full dash ends
  each cycle at v ← decay·v + accel, so the speed nears V = player_speed geometrically
  and cycle k covers V + (v_{k−1} − V)·player_step: reach(t) = V·t + (v0 − V)·
  player_step·(1 − decay^t)/(1 − decay), with v0 the speed already toward the ball.  The search stops
  after `horizon` cycles (default: intercept_horizon) and then returns horizon + 1
  and the last predicted point.
  """
  if horizon < 0:
    horizon = c.intercept_horizon
  slack = c.kickable_radius - 0.1
  V = c.player_speed
  ball_path = c.ball_step / (1.0 - c.ball_decay)
  dash_lag = c.player_step / (1.0 - c.player_decay)
  ball_fade, player_fade = 1.0, 1.0       # decay^t, kept as running products: this loop is hot
  x, y = ball_x, ball_y
  for t in range(horizon + 1):
    travelled = ball_path * (1.0 - ball_fade)
    x, y = ball_x + ball_vx * travelled, ball_y + ball_vy * travelled
    dx, dy = x - me_x, y - me_y
    distance = math.sqrt(dx * dx + dy * dy)
    v0 = (me_vx * dx + me_vy * dy) / max(distance, 1e-9)
    if distance <= V * t + (v0 - V) * dash_lag * (1.0 - player_fade) + slack:
      return t, x, y
    ball_fade *= c.ball_decay
    player_fade *= c.player_decay
  return horizon + 1, x, y


@njit(cache=True)
def go_to_ball(me_x, me_y, me_vx, me_vy, ball_x, ball_y, ball_vx, ball_vy, c):
  """The dash (x, y) toward the interception point."""
  _, x, y = intercept(me_x, me_y, me_vx, me_vy, ball_x, ball_y, ball_vx, ball_vy, c)
  return dash_toward(me_x, me_y, me_vx, me_vy, x, y, c)
