"""Kicks that give the ball a wanted velocity, shared by HoldBall, PassBall and the takers.

Each takes the kicker as object `me` of one agent's belief arrays `pos`, `vel` (the ball
is object 0) and its body direction `heading`.
"""

import math

from keepaway_mj import server
from keepaway_mj.kernels import kernel
from keepaway_mj.server import KICK


@kernel
def kick_gain(me, pos, heading, c):
  """m/cycle of ball acceleration a full-power kick by object `me` gives: kick_accel_full ·
  the kick factor f."""
  dx, dy = pos[0, 0] - pos[me, 0], pos[0, 1] - pos[me, 1]
  distance = math.sqrt(dx * dx + dy * dy)
  angle = server.wrap_angle(math.atan2(dy, dx) - heading)
  return c.kick_accel_full * server.kick_effectiveness(
      distance, angle, c.touch, c.kickable_margin, c.kick_dir_weight, c.kick_dist_weight)


@kernel
def kick_accel(heading, ax, ay, gain, out):
  """Fills `out` with the kick that adds (ax, ay) to the ball, at most full power."""
  need = math.sqrt(ax * ax + ay * ay)
  out[0] = KICK
  out[1] = min(1.0, need / gain)
  out[2] = server.wrap_angle(math.atan2(ay, ax) - heading) / math.pi


@kernel
def kick_to_velocity(me, pos, vel, heading, want_vx, want_vy, c, out):
  """Fills `out` with the kick that changes the ball's velocity to (want_vx, want_vy), as near as
  one kick can; returns the fraction of full power it would need (> 1: out of reach)."""
  want_vx, want_vy = server.clip_norm(want_vx, want_vy, c.ball_speed_max)
  ax, ay = want_vx - vel[0, 0], want_vy - vel[0, 1]
  gain = kick_gain(me, pos, heading, c)
  kick_accel(heading, ax, ay, gain, out)
  return math.sqrt(ax * ax + ay * ay) / gain


@kernel
def accelerate_to_velocity(me, pos, vel, heading, want_vx, want_vy, c, out):
  """Fills `out` with the framework's `accelerateBallToVelocity(want)`: the kick that changes the
  ball's velocity to (want_vx, want_vy) if one kick can (the change below ball_accel_max and
  within full power); otherwise the full-power kick whose result points along `want`, its
  sideways part cancelling the ball's own (as far as the kick reaches), only slower.
  (`kick_to_velocity` instead kicks along the change, which leaves the ball off that line.)"""
  ax, ay = want_vx - vel[0, 0], want_vy - vel[0, 1]
  need = math.sqrt(ax * ax + ay * ay)
  gain = kick_gain(me, pos, heading, c)
  if need < c.ball_accel_max and need <= gain:
    kick_accel(heading, ax, ay, gain, out)
    return
  aim = math.atan2(want_vy, want_vx)
  across = -vel[0, 0] * math.sin(aim) + vel[0, 1] * math.cos(aim)   # the ball's speed across the aim
  # asinDeg clamps its argument to [-1, 1].
  angle = aim - math.asin(max(-1.0, min(1.0, across / gain)))
  out[0], out[1] = KICK, 1.0
  out[2] = server.wrap_angle(angle - heading) / math.pi


@kernel
def kick_to_spot(me, pos, vel, heading, x, y, c, out):
  """Fills `out` with the kick that puts the ball on (x, y) next cycle; returns the power fraction
  needed (> 1: one kick cannot)."""
  return kick_to_velocity(me, pos, vel, heading, x - pos[0, 0], y - pos[0, 1], c, out)


@kernel
def freeze_ball(me, pos, vel, heading, c, out):
  """Fills `out` with freezeBall's kick: stop the ball, or, if it would then lie out of easy
  reach of where the body will be (freeze_reach_fraction × the kickable radius), kick it
  toward the body instead, to freeze_fallback_fraction × the kickable radius (or
  freeze_fallback_margin nearer than it is) from there, by `accelerate_to_velocity`."""
  ball_x, ball_y, ball_vx, ball_vy = pos[0, 0], pos[0, 1], vel[0, 0], vel[0, 1]
  need = kick_to_velocity(me, pos, vel, heading, 0.0, 0.0, c, out)
  left = max(0.0, 1.0 - 1.0 / need) if need > 0.0 else 0.0     # the speed a full kick leaves
  nx, ny = pos[me, 0] + vel[me, 0], pos[me, 1] + vel[me, 1]
  dx, dy = ball_x + left * ball_vx - nx, ball_y + left * ball_vy - ny
  if dx * dx + dy * dy < (c.freeze_reach_fraction * c.kickable_radius) ** 2:
    return
  bx, by = ball_x - nx, ball_y - ny
  d = math.sqrt(bx * bx + by * by)
  r = min(c.freeze_fallback_fraction * c.kickable_radius, d - c.freeze_fallback_margin)
  x, y = (nx + r * bx / d, ny + r * by / d) if d > 0.0 else (nx, ny)
  accelerate_to_velocity(me, pos, vel, heading, x - ball_x, y - ball_y, c, out)


@kernel
def kick_close_to_body(me, pos, vel, heading, x, y, c, out):
  """Fills `out` with kickBallCloseToBody's command to put the ball on (x, y) next cycle.

  If one kick cannot, a moving ball is stopped first; a slow one gets the full-power
  kick toward the spot, which falls short and is finished next cycle (stopping a
  resting ball would be a zero kick, and the ball would never move).
  """
  if kick_to_spot(me, pos, vel, heading, x, y, c, out) > 1.0 and (
      vel[0, 0] * vel[0, 0] + vel[0, 1] * vel[0, 1] > c.freeze_speed ** 2):
    freeze_ball(me, pos, vel, heading, c, out)
