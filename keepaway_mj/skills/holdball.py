"""HoldBall: keep the ball kickable, placed on the side away from the nearest opponent.

After the framework's `holdBall(ratio)`: with the opponent nearest the ball within
shield_range of it, the ball goes to the spot `distance` (the radii plus `ratio` × the
kickable margin) from where the body will be next cycle, in the direction from that
opponent to the player turned hold_offset to the side the opponent's body (as last seen) is
not turned to; otherwise straight ahead of the body.  The ball is placed in one kick
(`kickBallCloseToBody`: if one kick cannot, a moving ball is stopped first and a slow one
gets the full-power kick toward the spot).  Its "already there" test is kept as the
framework writes it, since the server's holders play by it: the ball (now) within
hold_turn_distance of the point `ratio` m from the body (now), in the spot's body-relative
angle read as a global one; then, if the body coasting stays
within hold_turn_reach × kickable of the ball's next position, the player turns toward the
opponent goal, (±pitch_half_length, 0) in the team's frame, instead of kicking.
"""

import math

from keepaway_mj.kernels import kernel
from keepaway_mj.server import wrap_angle
from keepaway_mj.skills.kicking import kick_close_to_body
from keepaway_mj.skills.movement import turn_toward

# An opponent facing straight away from the player reads, in the framework's angles folded
# into (−180°, 180°], as +180°; our wrap may give −180° less this.
FOLD = 1e-9


@kernel
def hold_spot(me, pos, vel, heading, opp, opp_heading, distance, c):
  """(x, y): where the ball held by object `me`, shielded from object `opp`, should be next
  cycle.

  `opp_heading` NaN (the opponent's body not perceived) puts the spot straight away.
  """
  me_x, me_y = pos[me, 0], pos[me, 1]
  opp_x, opp_y = pos[opp, 0], pos[opp, 1]
  next_x, next_y = me_x + vel[me, 0], me_y + vel[me, 1]
  if (pos[0, 0] - opp_x) ** 2 + (pos[0, 1] - opp_y) ** 2 < c.shield_range ** 2:
    away = math.atan2(me_y - opp_y, me_x - opp_x)
    angle = away
    if not math.isnan(opp_heading):
      # The framework's sign: +hold_offset when the opponent's body is turned clockwise of
      # (or along) the line to the player, so the ball lies where it does not face.  An
      # opponent facing straight away counts as +180°, a tie that whole-degree sees do
      # produce.
      turned = wrap_angle(opp_heading - away)
      if turned < -math.pi + FOLD:
        turned = math.pi
      side = 1.0 if turned <= 0.0 else -1.0
      angle = away + side * c.hold_offset
  else:
    angle = heading
  return next_x + distance * math.cos(angle), next_y + distance * math.sin(angle)


@kernel
def hold_ball(me, pos, vel, heading, opp, opp_heading, distance, ratio, goal_x, c, out):
  """Fills `out` with object `me`'s HoldBall command this cycle, shielding from object `opp`
  whose body faces `opp_heading` (NaN: not perceived, shield straight away); `ratio` is
  holdBall's argument and `goal_x` the opponent goal's x (−pitch_half_length for the
  takers)."""
  x, y = hold_spot(me, pos, vel, heading, opp, opp_heading, distance, c)
  me_x, me_y, me_vx, me_vy = pos[me, 0], pos[me, 1], vel[me, 0], vel[me, 1]
  ball_x, ball_y = pos[0, 0], pos[0, 1]
  next_x, next_y = me_x + me_vx, me_y + me_vy
  # The test as written: the spot's angle relative to the body, used as a global angle,
  # `ratio` metres (not the spot's distance) from the body's position now.  Global in the
  # player's own frame: the takers' (the right side's) is turned by 180° (goal_x < 0).
  rel = wrap_angle(math.atan2(y - next_y, x - next_x) - heading)
  if goal_x < 0.0:
    rel += math.pi
  px, py = me_x + ratio * math.cos(rel), me_y + ratio * math.sin(rel)
  if (ball_x - px) ** 2 + (ball_y - py) ** 2 < c.hold_turn_distance ** 2:
    nx, ny = ball_x + vel[0, 0], ball_y + vel[0, 1]
    if (next_x - nx) ** 2 + (next_y - ny) ** 2 < (c.hold_turn_reach * c.kickable_radius) ** 2:
      goal = math.atan2(-next_y, goal_x - next_x)
      turn_toward(heading, goal, math.sqrt(me_vx ** 2 + me_vy ** 2), c, out)
      return
  kick_close_to_body(me, pos, vel, heading, x, y, c, out)
