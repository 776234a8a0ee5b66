"""GoToBall: toward the framework's own choice of interception point.

The point comes from `interception.intercept_ball` (`predictCommandToInterceptBall`); the
command, close to it, from `close_interception.intercept_close` (`interceptClose`), else
from `movement.move_command` (`predictCommandToMoveToPos`), paced to arrive just in time.
"""

import math

from keepaway_mj.kernels import kernel
from keepaway_mj.skills.close_interception import intercept_close, turn_to_forward
from keepaway_mj.skills.interception import intercept_ball
from keepaway_mj.skills.motion import coast
from keepaway_mj.skills.movement import move_command

# Team-frame 0° in the server's frame.  The framework's left team (the keepers) plays in the
# server's coordinates, the right team (the takers) in them turned 180°; interceptClose wants
# to end facing its team's 0° and prefers the dash target with the larger team-frame x.
KEEPERS_FORWARD, TAKERS_FORWARD = 0.0, math.pi


@kernel
def nearest_known_distance(pos, conf, x, y, first, last, c):
  """Distance from (x, y) to the nearest of objects [first, last) believed with at least the
  known confidence (the framework's `getClosestInSetTo`); inf if there is none."""
  best = math.inf
  for j in range(first, last):
    if conf[j] >= c.known_confidence:
      best = min(best, math.sqrt((pos[j, 0] - x) ** 2 + (pos[j, 1] - y) ** 2))
  return best


@kernel
def intercept_command(t, x, y, me, pos, vel, heading, forward, opp_distance, c, out):
  """Fills `out` with object `me`'s command toward interception (t, x, y): interceptClose's
  when it is fewer than close_intercept_cycles away and it has one (`intercept_close`'s
  arguments); else, already coasting to within intercept_settle of the point, a turn toward
  the team's 0°; else predictCommandToMoveToPos's, paced to arrive at cycle t."""
  if t < c.close_intercept_cycles and intercept_close(me, pos, vel, heading, forward,
                                                      opp_distance, c, out):
    return
  me_x, me_y, me_vx, me_vy = pos[me, 0], pos[me, 1], vel[me, 0], vel[me, 1]
  qx, qy = coast(me_x, me_y, me_vx, me_vy, min(t, c.intercept_coast_cycles), c)
  if (qx - x) ** 2 + (qy - y) ** 2 < c.intercept_settle ** 2:
    turn_to_forward(me_vx, me_vy, heading, forward, c, out)
    return
  move_command(me_x, me_y, me_vx, me_vy, heading, x, y, t, c, out)


@kernel
def go_to_ball(me, pos, vel, heading, forward, opp_distance, chase, c, out):
  """Fills `out` with object `me`'s command toward the interception point; returns the cycles
  it needs.

  `forward` is the team's 0° heading (`KEEPERS_FORWARD` or `TAKERS_FORWARD`),
  `opp_distance` the distance to the nearest known opponent, both for `intercept_close`,
  and `chase` the player's interception memory (`intercept_ball`).
  """
  t, x, y = intercept_ball(me, pos, vel, heading, chase, c)
  intercept_command(t, x, y, me, pos, vel, heading, forward, opp_distance, c, out)
  return t
