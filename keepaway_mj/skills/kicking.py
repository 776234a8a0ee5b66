"""Kicks that give the ball a wanted velocity, shared by HoldBall, PassBall and the takers."""

import math

from keepaway_mj import server
from keepaway_mj.kernels import kernel
from keepaway_mj.skills.movement import KICK


@kernel
def kick_gain(me_x, me_y, heading, ball_x, ball_y, c):
  """m/cycle of ball acceleration a full-power kick gives from here: 2.7 · the kick factor f."""
  dx, dy = ball_x - me_x, ball_y - me_y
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
def kick_to_velocity(me_x, me_y, heading, ball_x, ball_y, ball_vx, ball_vy, want_vx, want_vy, c,
                     out):
  """Fills `out` with the kick that changes the ball's velocity to (want_vx, want_vy), as near as
  one kick can; returns the fraction of full power it would need (> 1: out of reach)."""
  want_vx, want_vy = server.clip_norm(want_vx, want_vy, c.ball_speed_max)
  ax, ay = want_vx - ball_vx, want_vy - ball_vy
  gain = kick_gain(me_x, me_y, heading, ball_x, ball_y, c)
  kick_accel(heading, ax, ay, gain, out)
  return math.sqrt(ax * ax + ay * ay) / gain


@kernel
def kick_to_spot(me_x, me_y, heading, ball_x, ball_y, ball_vx, ball_vy, x, y, c, out):
  """Fills `out` with the kick that puts the ball on (x, y) next cycle; returns the power fraction
  needed (> 1: one kick cannot)."""
  return kick_to_velocity(me_x, me_y, heading, ball_x, ball_y, ball_vx, ball_vy, x - ball_x,
                          y - ball_y, c, out)


@kernel
def freeze_ball(me_x, me_y, me_vx, me_vy, heading, ball_x, ball_y, ball_vx, ball_vy, c, out):
  """Fills `out` with freezeBall's kick: stop the ball, or, if it would then lie out of easy
  reach of where the body will be (0.8 × 1.085 m), kick it toward the body instead, to
  0.7 × 1.085 m (or 0.1 m nearer than it is) from there."""
  need = kick_to_velocity(me_x, me_y, heading, ball_x, ball_y, ball_vx, ball_vy, 0.0, 0.0, c, out)
  left = max(0.0, 1.0 - 1.0 / need) if need > 0.0 else 0.0     # the speed a full kick leaves
  nx, ny = me_x + me_vx, me_y + me_vy
  dx, dy = ball_x + left * ball_vx - nx, ball_y + left * ball_vy - ny
  if dx * dx + dy * dy < (c.freeze_reach_fraction * c.kickable_radius) ** 2:
    return
  bx, by = ball_x - nx, ball_y - ny
  d = math.sqrt(bx * bx + by * by)
  r = min(c.freeze_fallback_fraction * c.kickable_radius, d - c.freeze_fallback_margin)
  x, y = (nx + r * bx / d, ny + r * by / d) if d > 0.0 else (nx, ny)
  kick_to_spot(me_x, me_y, heading, ball_x, ball_y, ball_vx, ball_vy, x, y, c, out)


@kernel
def kick_close_to_body(me_x, me_y, me_vx, me_vy, heading, ball_x, ball_y, ball_vx, ball_vy, x, y,
                       c, out):
  """Fills `out` with kickBallCloseToBody's command to put the ball on (x, y) next cycle.

  If one kick cannot, a moving ball is stopped first; a slow one gets the full-power
  kick toward the spot, which falls short and is finished next cycle (stopping a
  resting ball would be a zero kick, and the ball would never move).
  """
  if kick_to_spot(me_x, me_y, heading, ball_x, ball_y, ball_vx, ball_vy, x, y, c, out) > 1.0 and (
      ball_vx * ball_vx + ball_vy * ball_vy > c.freeze_speed ** 2):
    freeze_ball(me_x, me_y, me_vx, me_vy, heading, ball_x, ball_y, ball_vx, ball_vy, c, out)
