"""HoldBall: keep the ball kickable, placed on the side away from the nearest opponent.

After the framework's `holdBall(ratio)`: with the opponent nearest the ball within 5 m of
it, the ball goes to the spot `distance` (the radii plus `ratio` × the kickable margin) from
where the body will be next cycle, in the direction from that opponent to the player turned
45° to the side the opponent's body (as last seen) is not turned to; otherwise straight
ahead of the body.  The ball is placed in one kick (`kickBallCloseToBody`: if one kick
cannot, a moving ball is stopped first and a slow one gets the full-power kick toward the
spot).  Its "already there" test is kept as the framework writes it, since the server's
holders play by it: the ball (now) within 0.3 m of the point `ratio` m from the body (now),
in the spot's body-relative angle read as a global one; then, if the body coasting stays
within 0.85 × kickable of the ball's next position, the player turns toward the opponent
goal, (±52.5, 0) in the team's frame, instead of kicking.
"""

import math

from keepaway_mj.kernels import kernel
from keepaway_mj.server import wrap_angle
from keepaway_mj.skills.kicking import kick_close_to_body
from keepaway_mj.skills.movement import turn_toward


@kernel
def hold_spot(me_x, me_y, me_vx, me_vy, heading, ball_x, ball_y, opp_x, opp_y, opp_heading,
              distance, c):
  """(x, y): where the held ball should be next cycle.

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
    angle = heading
  return next_x + distance * math.cos(angle), next_y + distance * math.sin(angle)


@kernel
def hold_ball(me_x, me_y, me_vx, me_vy, heading, ball_x, ball_y, ball_vx, ball_vy, opp_x, opp_y,
              distance, ratio, goal_x, c, out, opp_heading=math.nan):
  """Fills `out` with this cycle's HoldBall command, shielding from the opponent at (opp_x, opp_y)
  whose body faces `opp_heading` (NaN: not perceived, shield straight away); `ratio` is
  holdBall's argument and `goal_x` the opponent goal's x (−52.5 for the takers)."""
  x, y = hold_spot(me_x, me_y, me_vx, me_vy, heading, ball_x, ball_y, opp_x, opp_y,
                   opp_heading, distance, c)
  next_x, next_y = me_x + me_vx, me_y + me_vy
  # The test as written: the spot's angle relative to the body, used as a global angle,
  # `ratio` metres (not the spot's distance) from the body's position now.
  rel = wrap_angle(math.atan2(y - next_y, x - next_x) - heading)
  px, py = me_x + ratio * math.cos(rel), me_y + ratio * math.sin(rel)
  if (ball_x - px) ** 2 + (ball_y - py) ** 2 < c.hold_turn_distance ** 2:
    nx, ny = ball_x + ball_vx, ball_y + ball_vy
    if (next_x - nx) ** 2 + (next_y - ny) ** 2 < (c.hold_turn_reach * c.kickable_radius) ** 2:
      goal = math.atan2(-next_y, goal_x - next_x)
      turn_toward(heading, goal, math.sqrt(me_vx ** 2 + me_vy ** 2), c, out)
      return
  kick_close_to_body(me_x, me_y, me_vx, me_vy, heading, ball_x, ball_y, ball_vx, ball_vy, x, y, c,
                     out)
