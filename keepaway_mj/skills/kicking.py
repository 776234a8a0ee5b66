"""Kicks and dashes that reach a wanted velocity, shared by HoldBall, PassBall and the takers."""

import math

from numba import njit

from keepaway_mj import server


@njit(cache=True)
def kick_gain(me_x, me_y, heading, ball_x, ball_y, c):
  """m/cycle of ball velocity a unit kick gives from here: 2.7 · the kick factor f."""
  dx, dy = ball_x - me_x, ball_y - me_y
  distance = math.sqrt(dx * dx + dy * dy)
  angle = server.wrap_angle(math.atan2(dy, dx) - heading)
  return c.kick_accel_full * server.kick_effectiveness(
      distance, angle, c.touch, c.kickable_margin, c.kick_dir_weight, c.kick_dist_weight)


@njit(cache=True)
def kick_to_velocity(me_x, me_y, heading, ball_x, ball_y, ball_vx, ball_vy, want_vx, want_vy, c):
  """The kick vector that changes the ball's velocity to (want_vx, want_vy), as near as one kick can.

  Returns (kick_x, kick_y, reached): `reached` is False when one kick falls short, in
  which case the kick goes full power along the needed change.
  """
  want_vx, want_vy = server.clip_norm(want_vx, want_vy, c.ball_speed_max)
  ax, ay = want_vx - ball_vx, want_vy - ball_vy
  gain = kick_gain(me_x, me_y, heading, ball_x, ball_y, c)
  need = math.sqrt(ax * ax + ay * ay)
  if need <= gain:
    return ax / gain, ay / gain, True
  return ax / need, ay / need, False


@njit(cache=True)
def dash_to_stop(vx, vy, c):
  """The dash that brings a player moving at (vx, vy) m/cycle to rest in one cycle."""
  # A dash of power p ends the cycle at decay·v + accel·p.
  scale = -c.player_decay / c.dash_accel_full
  return server.clip_norm(vx * scale, vy * scale, 1.0)


@njit(cache=True)
def dash_toward(me_x, me_y, vx, vy, x, y, c):
  """The dash that carries a player to (x, y) and slows it there rather than overshooting."""
  dx, dy = x - me_x, y - me_y
  distance = math.sqrt(dx * dx + dy * dy)
  if distance < 1e-9:
    return dash_to_stop(vx, vy, c)
  # Aim to end the cycle at the speed that still leaves the distance to cover.
  speed = min(c.player_speed, distance)
  want_x, want_y = dx / distance * speed, dy / distance * speed
  return server.clip_norm((want_x - c.player_decay * vx) / c.dash_accel_full,
                          (want_y - c.player_decay * vy) / c.dash_accel_full, 1.0)


@njit(cache=True)
def turn_to(heading, angle, speed, c):
  """The turn command that faces `angle` (radians), as far as one cycle's turn allows."""
  delta = server.wrap_angle(angle - heading)
  return max(-1.0, min(1.0, delta * (1.0 + c.turn_inertia * speed) / c.turn_full))
