"""HoldBall: keep the ball kickable, shielded on the side away from the nearest opponent."""

import math

from numba import njit

from keepaway_mj import server
from keepaway_mj.skills.kicking import kick_to_velocity


@njit(cache=True)
def held_spot(me_x, me_y, ball_x, ball_y, want_angle, c):
  """Where the ball should be next cycle: hold_distance from the body, turned toward
  `want_angle` by at most shield_step so it goes round the body, not through it."""
  now = math.atan2(ball_y - me_y, ball_x - me_x)
  step = max(-c.shield_step, min(c.shield_step, server.wrap_angle(want_angle - now)))
  angle = now + step
  return me_x + c.hold_distance * math.cos(angle), me_y + c.hold_distance * math.sin(angle)


@njit(cache=True)
def hold_ball(me_x, me_y, me_vx, me_vy, heading, ball_x, ball_y, ball_vx, ball_vy, opp_x, opp_y,
              c):
  """The kick (x, y) that holds the ball one more cycle, shielded from the opponent at (opp_x, opp_y).

  Within shield_range the ball is kept directly away from that opponent; otherwise it
  stays on the side where it is.  The spot is taken around where the player will be
  after the cycle, since a player being pushed keeps moving.
  """
  next_x, next_y = me_x + me_vx * c.player_step, me_y + me_vy * c.player_step
  ox, oy = next_x - opp_x, next_y - opp_y
  if math.sqrt(ox * ox + oy * oy) <= c.shield_range:
    want = math.atan2(oy, ox)
  else:
    want = math.atan2(ball_y - next_y, ball_x - next_x)
  x, y = held_spot(next_x, next_y, ball_x, ball_y, want, c)
  # The ball is to land on the spot after one cycle of rolling.
  kx, ky, _ = kick_to_velocity(me_x, me_y, heading, ball_x, ball_y, ball_vx, ball_vy,
                               (x - ball_x) / c.ball_step, (y - ball_y) / c.ball_step, c)
  return kx, ky
