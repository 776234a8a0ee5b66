"""HoldBall: keep the ball kickable, placed on the side away from the nearest opponent.

After the framework's `holdBall`: with an opponent within 5 m the ball goes to the
spot `hold_distance` from where the body will be next cycle, in the direction from
that opponent to the player; otherwise straight ahead of the body.  (The framework
turns the spot 45° from the side the opponent's body faces; with full vision that
live-locks our game, see the README's "Where we differ".)  The ball is placed in one
kick (`kickBallCloseToBody`: if one kick cannot, a moving ball is stopped first and
a slow one gets the full-power kick toward the spot); if it will already lie within
0.3 m of the spot, the player turns its body away from the opponent instead, which
keeps the ball shielded and the next kick strong.
"""

import math

from numba import njit

from keepaway_mj.skills.kicking import kick_close_to_body
from keepaway_mj.skills.movement import turn_toward


@njit(cache=True)
def hold_spot(me_x, me_y, me_vx, me_vy, heading, opp_x, opp_y, distance, c):
  """(x, y, facing): where the held ball should be next cycle, and which way to face (the
  direction of the spot from the body)."""
  next_x, next_y = me_x + me_vx, me_y + me_vy
  ox, oy = next_x - opp_x, next_y - opp_y
  # Straight away from an opponent within range: the framework offsets the spot 45° to the
  # side the opponent's body is not turned to, and opponents' bodies are not in our beliefs.
  angle = math.atan2(oy, ox) if ox * ox + oy * oy <= c.shield_range ** 2 else heading
  return next_x + distance * math.cos(angle), next_y + distance * math.sin(angle), angle


@njit(cache=True)
def hold_ball(me_x, me_y, me_vx, me_vy, heading, ball_x, ball_y, ball_vx, ball_vy, opp_x, opp_y,
              distance, c, out):
  """Fills `out` with this cycle's HoldBall command, shielding from the opponent at (opp_x, opp_y)."""
  x, y, facing = hold_spot(me_x, me_y, me_vx, me_vy, heading, opp_x, opp_y, distance, c)
  nx, ny = ball_x + ball_vx, ball_y + ball_vy
  if (nx - x) ** 2 + (ny - y) ** 2 <= c.hold_turn_distance ** 2:
    turn_toward(heading, facing, math.sqrt(me_vx ** 2 + me_vy ** 2), c, out)
    return
  kick_close_to_body(me_x, me_y, me_vx, me_vy, heading, ball_x, ball_y, ball_vx, ball_vy, x, y, c,
                     out)
