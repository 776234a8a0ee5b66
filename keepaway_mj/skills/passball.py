"""PassBall(k): kickTo(teammate, 1.2), a kick that arrives at about 1.2 m/cycle.

A ball with stored speed v0 covers (v0 − v_a)/(1 − decay) m before it slows to v_a,
so a pass over D metres starts at v0 = v_a + D·(1 − decay).  After the framework's
`kickTo`: if that exceeds the ball's top speed, kick at full power when the ball
still leaves faster than 0.85 × 2.7 m/cycle, else stop it where a kick is strong
(f > 0.85) and otherwise bring it in front of the body; if one kick would need more
than 105% of the power available where the ball lies (130% with an opponent within
2 m), first kick the ball to the spot 0.497 m in front of the body.  Later kicks
continue the pass while the ball stays kickable; they are not new decisions.
"""

import math

from keepaway_mj.kernels import kernel
from keepaway_mj.skills.kicking import freeze_ball, kick_close_to_body, kick_gain, kick_to_velocity


@kernel
def pass_speed(distance, c):
  """Starting speed (m/cycle) for a pass over `distance` m to arrive at pass_arrival_speed."""
  return c.pass_arrival_speed + distance * (1.0 - c.ball_decay)


@kernel
def pass_ball(me_x, me_y, me_vx, me_vy, heading, ball_x, ball_y, ball_vx, ball_vy, to_x, to_y,
              pressed, c, out):
  """Fills `out` with this cycle's kick of a pass to (to_x, to_y); returns True if it sends the
  ball on its way (False: a preparing kick).  `pressed`: an opponent is within 2 m."""
  dx, dy = to_x - ball_x, to_y - ball_y
  distance = max(math.sqrt(dx * dx + dy * dy), 1e-9)
  ux, uy = dx / distance, dy / distance
  speed = pass_speed(distance, c)
  gain = kick_gain(me_x, me_y, heading, ball_x, ball_y, c)
  if speed > c.ball_speed_max:
    # The fastest ball one kick can send this way: full power along the needed change.
    along = ball_vx * ux + ball_vy * uy
    across = -ball_vx * uy + ball_vy * ux
    reach = gain * gain - across * across
    fastest = along + math.sqrt(reach) if reach > 0.0 else 0.0
    if fastest < c.pass_full_power_fraction * c.ball_speed_max:
      if gain > c.pass_full_power_fraction * c.ball_speed_max:
        freeze_ball(me_x, me_y, me_vx, me_vy, heading, ball_x, ball_y, ball_vx, ball_vy, c, out)
      else:
        _to_front(me_x, me_y, me_vx, me_vy, heading, ball_x, ball_y, ball_vx, ball_vy, c, out)
      return False
    speed = c.ball_speed_max
  need = kick_to_velocity(me_x, me_y, heading, ball_x, ball_y, ball_vx, ball_vy, ux * speed,
                          uy * speed, c, out)
  margin = c.pass_power_margin_pressed if pressed else c.pass_power_margin
  if need > margin:
    _to_front(me_x, me_y, me_vx, me_vy, heading, ball_x, ball_y, ball_vx, ball_vy, c, out)
    return False
  return True


@kernel
def _to_front(me_x, me_y, me_vx, me_vy, heading, ball_x, ball_y, ball_vx, ball_vy, c, out):
  """Too weak from here: kickBallCloseToBody(0), the ball to the spot just ahead of the body."""
  x = me_x + me_vx + c.front_distance * math.cos(heading)
  y = me_y + me_vy + c.front_distance * math.sin(heading)
  kick_close_to_body(me_x, me_y, me_vx, me_vy, heading, ball_x, ball_y, ball_vx, ball_vy, x, y, c,
                     out)
