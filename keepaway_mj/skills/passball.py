"""PassBall(k): kick toward a teammate so the ball arrives at about 1.2 m/cycle.

A ball at speed v0 rolls until it slows to v_a over (v0 − v_a)·step/(1 − decay) m,
so a pass over D metres starts at v0 = v_a + D·(1 − decay)/step, capped at speed_max.
When one kick cannot reach that velocity, or the ball's path would run through the
passer's own body, the pass takes more kicks: the later ones are not new decisions.
"""

import math

from numba import njit

from keepaway_mj.skills.holdball import held_spot
from keepaway_mj.skills.kicking import kick_to_velocity


@njit(cache=True)
def pass_speed(distance, c):
  """Starting speed (m/cycle) for a pass over `distance` m to arrive at pass_arrival_speed."""
  return min(c.ball_speed_max,
             c.pass_arrival_speed + distance * (1.0 - c.ball_decay) / c.ball_step)


@njit(cache=True)
def pass_ball(me_x, me_y, heading, ball_x, ball_y, ball_vx, ball_vy, to_x, to_y, c):
  """(kick_x, kick_y, last): this cycle's kick of a pass to (to_x, to_y); `last` if it completes it."""
  dx, dy = to_x - ball_x, to_y - ball_y
  distance = max(math.sqrt(dx * dx + dy * dy), 1e-9)
  ux, uy = dx / distance, dy / distance
  # Does the ball's line toward the target pass through the passer?
  px, py = me_x - ball_x, me_y - ball_y
  along = px * ux + py * uy
  across = abs(px * uy - py * ux)
  if along > 0.0 and across < c.touch + 0.05:
    # Take the ball round the body to the target's side first.
    x, y = held_spot(me_x, me_y, ball_x, ball_y, math.atan2(uy, ux), c)
    kx, ky, _ = kick_to_velocity(me_x, me_y, heading, ball_x, ball_y, ball_vx, ball_vy,
                                 (x - ball_x) / c.ball_step, (y - ball_y) / c.ball_step, c)
    return kx, ky, False
  speed = pass_speed(distance, c)
  return kick_to_velocity(me_x, me_y, heading, ball_x, ball_y, ball_vx, ball_vy,
                          ux * speed, uy * speed, c)
