"""HoldBall: keep the ball kickable, placed on the side away from the nearest opponent.

After the framework's `holdBall`: with the opponent nearest the ball within 5 m of it,
the ball goes to the spot `hold_distance` from where the body will be next cycle, in
the direction from that opponent to the player turned 45° to the side the opponent's
body (as last seen) is not turned to; otherwise straight ahead of the body.  The ball
is placed in one kick (`kickBallCloseToBody`: if one kick cannot, a moving ball is
stopped first and a slow one gets the full-power kick toward the spot); if it will
already lie within 0.3 m of the spot, the player turns its body away from the
opponent instead, which keeps the ball shielded and the next kick strong.
"""

import math

from numba import njit

from keepaway_mj.server import wrap_angle
from keepaway_mj.skills.kicking import kick_close_to_body
from keepaway_mj.skills.movement import turn_toward


@njit(cache=True)
def hold_spot(me_x, me_y, me_vx, me_vy, heading, ball_x, ball_y, opp_x, opp_y, opp_heading,
              distance, c):
  """(x, y, facing): where the held ball should be next cycle, and which way to face.

  `opp_heading` NaN (the opponent's body not perceived) puts the spot straight away.
  """
  next_x, next_y = me_x + me_vx, me_y + me_vy
  if (ball_x - opp_x) ** 2 + (ball_y - opp_y) ** 2 < c.shield_range ** 2:
    away = math.atan2(me_y - opp_y, me_x - opp_x)
    angle = away
    if not math.isnan(opp_heading):
      # The framework's sign: +45° when the opponent's body is turned clockwise of
      # (or along) the line to the player, so the ball lies where it does not face.
      # Its angles fold into (−180°, 180°]: an opponent facing straight away counts as
      # +180°, a tie that whole-degree sees do produce.
      turned = wrap_angle(opp_heading - away)
      if turned < -math.pi + 1e-9:
        turned = math.pi
      side = 1.0 if turned <= 0.0 else -1.0
      angle = away + side * c.hold_offset
  else:
    away = heading
    angle = heading
  return next_x + distance * math.cos(angle), next_y + distance * math.sin(angle), away


@njit(cache=True)
def hold_ball(me_x, me_y, me_vx, me_vy, heading, ball_x, ball_y, ball_vx, ball_vy, opp_x, opp_y,
              distance, c, out, opp_heading=math.nan):
  """Fills `out` with this cycle's HoldBall command, shielding from the opponent at (opp_x, opp_y)
  whose body faces `opp_heading` (NaN: not perceived, shield straight away)."""
  x, y, facing = hold_spot(me_x, me_y, me_vx, me_vy, heading, ball_x, ball_y, opp_x, opp_y,
                           opp_heading, distance, c)
  nx, ny = ball_x + ball_vx, ball_y + ball_vy
  if (nx - x) ** 2 + (ny - y) ** 2 <= c.hold_turn_distance ** 2:
    turn_toward(heading, facing, math.sqrt(me_vx ** 2 + me_vy ** 2), c, out)
    return
  kick_close_to_body(me_x, me_y, me_vx, me_vy, heading, ball_x, ball_y, ball_vx, ball_vy, x, y, c,
                     out)
