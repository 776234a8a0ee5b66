"""PassBall(k): kickTo(teammate, pass_arrival_speed), a kick that arrives at about that speed.

A ball with stored speed v0 covers (v0 − v_a)/(1 − decay) m before it slows to v_a; a
pass over D metres starts at the framework's `getKickSpeedToTravel`, v_a / decay^n with n
the series' cycle count to cover D rounded to a whole number (`motion.kick_speed_to_travel`,
within the rounding of the exact v_a + D·(1 − decay), `motion.start_speed`).  After
the framework's `kickTo`: if that exceeds the ball's top speed, kick at full power when the
ball still leaves faster than pass_full_power_fraction × its top speed, else stop it where
a kick is strong (f above that fraction) and otherwise bring it in front of the body; if one
kick would need more than pass_power_margin of the power available where the ball lies
(pass_power_margin_pressed with an opponent within pass_pressed_range), first kick the ball
to the spot front_distance in front of the body.  Later kicks continue the pass while the
ball stays kickable; they are not new decisions.
"""

import math

from keepaway_mj.kernels import kernel
from keepaway_mj.skills.kicking import (accelerate_to_velocity, freeze_ball, kick_close_to_body,
                                        kick_gain)
from keepaway_mj.skills.motion import kick_speed_to_travel

# A pass to where the ball already is asks for no speed rather than dividing by zero.
SHORTEST = 1e-9


@kernel
def pass_speed(distance, c):
  """Starting speed (m/cycle) for a pass over `distance` m to arrive at about
  pass_arrival_speed, as the framework's `getKickSpeedToTravel` has it."""
  return kick_speed_to_travel(distance, c.pass_arrival_speed, c.ball_decay)


@kernel
def pass_ball(me, pos, vel, heading, to, pressed, c, out):
  """Fills `out` with object `me`'s kick this cycle of a pass to object `to`; returns True if it
  sends the ball on its way (False: a preparing kick).  `pressed`: an opponent is within
  pass_pressed_range of the ball."""
  ball_x, ball_y, ball_vx, ball_vy = pos[0, 0], pos[0, 1], vel[0, 0], vel[0, 1]
  dx, dy = pos[to, 0] - ball_x, pos[to, 1] - ball_y
  distance = max(math.sqrt(dx * dx + dy * dy), SHORTEST)
  ux, uy = dx / distance, dy / distance
  speed = pass_speed(distance, c)
  # kickTo: a ball that would pass through where the body will be next cycle is aimed to
  # stop short of the body, or to pass beyond it, along the same line.
  nx, ny = pos[me, 0] + vel[me, 0], pos[me, 1] + vel[me, 1]
  if (nx - ball_x - ux * speed) ** 2 + (ny - ball_y - uy * speed) ** 2 < c.touch ** 2:
    along = (pos[me, 0] - ball_x) * ux + (pos[me, 1] - ball_y) * uy    # the body's projection
    along = abs(along)
    speed = along - c.touch if speed < along else along + c.touch
  gain = kick_gain(me, pos, heading, c)
  if speed > c.ball_speed_max:
    # The fastest ball one kick can send this way: full power along the needed change.
    along = ball_vx * ux + ball_vy * uy
    across = -ball_vx * uy + ball_vy * ux
    reach = gain * gain - across * across
    fastest = along + math.sqrt(reach) if reach > 0.0 else 0.0
    if fastest < c.pass_full_power_fraction * c.ball_speed_max:
      if gain > c.pass_full_power_fraction * c.ball_speed_max:
        freeze_ball(me, pos, vel, heading, c, out)
      else:
        _to_front(me, pos, vel, heading, c, out)
      return False
    accelerate_to_velocity(me, pos, vel, heading, ux * speed, uy * speed, c, out)
    return True
  ax, ay = ux * speed - ball_vx, uy * speed - ball_vy
  need = math.sqrt(ax * ax + ay * ay) / gain
  margin = c.pass_power_margin_pressed if pressed else c.pass_power_margin
  if need > margin:
    _to_front(me, pos, vel, heading, c, out)
    return False
  accelerate_to_velocity(me, pos, vel, heading, ux * speed, uy * speed, c, out)
  return True


@kernel
def _to_front(me, pos, vel, heading, c, out):
  """Too weak from here: kickBallCloseToBody(0), the ball to the spot just ahead of the body."""
  x = pos[me, 0] + vel[me, 0] + c.front_distance * math.cos(heading)
  y = pos[me, 1] + vel[me, 1] + c.front_distance * math.sin(heading)
  kick_close_to_body(me, pos, vel, heading, x, y, c, out)
