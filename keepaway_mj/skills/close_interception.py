"""The framework's `interceptClose`: the ball in reach within two cycles, facing the team's 0°.

When the interception is fewer than close_intercept_cycles away, GoToBall's command comes
from here instead, if it has one (`predictCommandToInterceptBall`): a dash that puts the
ball in reach next cycle, or a turn toward the team's 0° heading that leaves it in reach,
or a collision with the ball (`collideWithBall`), or a braking dash.
"""

import math

import numpy as np

from keepaway_mj.kernels import kernel
from keepaway_mj.server import wrap_angle
from keepaway_mj.skills.motion import advance, drift
from keepaway_mj.skills.movement import dash_along, turn_toward

# Geometry.cc's "vertical" line: |cos| of its angle below this.
VERTICAL = 1e-4


@kernel
def turn_to_forward(vx, vy, heading, forward, c, out):
  """turnBodyToPoint(pos + pol(1, `forward`)), aimed from where the body will be next cycle:
  fills `out` with the turn toward the team's 0° for a player moving (vx, vy)."""
  turn_toward(heading, math.atan2(math.sin(forward) - vy, math.cos(forward) - vx),
              math.sqrt(vx * vx + vy * vy), c, out)


@kernel
def _dash_to(x, y, vx, vy, heading, tx, ty, c, out):
  """dashToPoint(T, 1): fills `out` with the dash that covers the distance to (tx, ty) along the
  body this cycle (at most the top speed); returns where the player ends, by `advance`."""
  ahead = (tx - x) * math.cos(heading) + (ty - y) * math.sin(heading)
  dash_along(heading, vx, vy, min(ahead, c.player_speed_max), c, out)
  nx, ny, _, _, _ = advance(x, y, vx, vy, heading, out, c)
  return nx, ny


@kernel
def _within(x, y, px, py, distance):
  """Whether (x, y) lies closer than `distance` to (px, py)."""
  return (x - px) ** 2 + (y - py) ** 2 < distance * distance


@kernel
def _collide_with_ball(me, pos, vel, heading, forward, c, out):
  """collideWithBall: fills `out` with a turn or dash after which object `me` touches the ball
  next cycle (both stop dead, and the player can then turn at once); False if there is none.

  It tries only with the ball within its speed plus the player's top speed.  The turn aims at
  one metre toward team-frame 0° from the current position, judged (as turnBodyToPoint does)
  from where the player coasts to; a turn leaves the player coasting, so it touches the ball
  only if the coast does.
  """
  me_x, me_y, me_vx, me_vy = pos[me, 0], pos[me, 1], vel[me, 0], vel[me, 1]
  ball_x, ball_y, ball_vx, ball_vy = pos[0, 0], pos[0, 1], vel[0, 0], vel[0, 1]
  ball_speed = math.sqrt(ball_vx * ball_vx + ball_vy * ball_vy)
  if (me_x - ball_x) ** 2 + (me_y - ball_y) ** 2 > (ball_speed + c.player_speed_max) ** 2:
    return False
  b1x, b1y = ball_x + ball_vx, ball_y + ball_vy
  turn_to_forward(me_vx, me_vy, heading, forward, c, out)
  if _within(me_x + me_vx, me_y + me_vy, b1x, b1y, c.touch):
    return True
  nx, ny = _dash_to(me_x, me_y, me_vx, me_vy, heading, b1x, b1y, c, out)
  return _within(nx, ny, b1x, b1y, c.touch)


@kernel
def intercept_close(me, pos, vel, heading, forward, opp_distance, c, out):
  """interceptClose: fills `out[:3]` with a command that has the ball in reach of object `me`
  within two cycles, facing the team's 0° heading `forward` if it can; returns False (the
  framework's CMD_ILLEGAL, `out` untouched) if it has none.

  `opp_distance` is the distance to the nearest opponent believed known.  In the
  framework's order:
    1. a dash along the body to where the body line, from where the player coasts to, meets
       the circle of radius player_radius + ball_radius + close_margin_share × kickable_margin
       round next cycle's ball (the crossing with the larger team-frame x first), else a dash
       straight for the ball; kept if it ends within close_dash_fraction × the kickable
       radius of the ball;
    2. with an opponent within close_opponent_range, that dash;
    3. else a turn toward team 0° that leaves the ball within close_turn_fraction × the
       kickable radius next cycle, or after a second turn the cycle after, taken at once if
       the body then lies within close_heading of it;
    4. else, facing farther off, collideWithBall, or a braking dash that leaves the ball
       within close_turn_fraction × the kickable radius the cycle after;
    5. else that turn (not within close_heading), else that dash.
  Beyond three cycles of the player's top speed and two of the ball's, plus the kickable
  radius, it has none: the framework's branches for that case need the ball within a
  fraction of the kickable radius of the coasting player in one or two cycles, a collision
  or one dash to it, which that distance rules out.

  Dashes are predicted with the exact power the task carries out (the framework's commands
  go out as whole numbers, ours do not).  The framework's geometry counts a line within
  ~1e-5 m of touching the circle as one crossing and then tries an unset second point; that
  sliver is taken here as two coincident crossings.
  """
  me_x, me_y, me_vx, me_vy = pos[me, 0], pos[me, 1], vel[me, 0], vel[me, 1]
  ball_x, ball_y, ball_vx, ball_vy = pos[0, 0], pos[0, 1], vel[0, 0], vel[0, 1]
  reach_limit = (3.0 * c.player_speed_max + (1.0 + c.ball_decay) * c.ball_speed_max
                 + c.kickable_radius)
  if (me_x - ball_x) ** 2 + (me_y - ball_y) ** 2 > reach_limit ** 2:
    return False
  speed = math.sqrt(me_vx * me_vx + me_vy * me_vy)
  b1x, b1y, b1vx, b1vy = drift(ball_x, ball_y, ball_vx, ball_vy, c.ball_decay)
  b2x, b2y = b1x + b1vx, b1y + b1vy
  dash_near = c.close_dash_fraction * c.kickable_radius
  turn_near = c.close_turn_fraction * c.kickable_radius
  wrong_way = abs(wrap_angle(forward - heading)) > c.close_heading

  collide, dash, turn, other = np.zeros(4), np.zeros(4), np.zeros(4), np.zeros(4)
  can_collide = _collide_with_ball(me, pos, vel, heading, forward, c, collide)

  # 1. One dash: the body line from the coast point, against the circle round the ball.
  ux, uy = math.cos(heading), math.sin(heading)
  px, py = me_x + me_vx, me_y + me_vy
  wx, wy = b1x - px, b1y - py
  along = wx * ux + wy * uy
  radius = c.player_radius + c.ball_radius + c.close_margin_share * c.kickable_margin
  disc = radius * radius - (wx * wx + wy * wy - along * along)
  can_dash = False
  if disc >= 0.0:
    # The larger team-frame x first; on a line along team-frame y (Geometry.cc's "vertical"
    # line) the larger team-frame y.
    lead = math.cos(heading - forward)
    if abs(lead) < VERTICAL:
      lead = math.sin(heading - forward)
    root = math.copysign(math.sqrt(disc), lead)
    for s in (along + root, along - root):
      nx, ny = _dash_to(me_x, me_y, me_vx, me_vy, heading, px + s * ux, py + s * uy, c, dash)
      if _within(nx, ny, b1x, b1y, dash_near):
        can_dash = True
        break
  if not can_dash:
    nx, ny = _dash_to(me_x, me_y, me_vx, me_vy, heading, b1x, b1y, c, dash)
    can_dash = _within(nx, ny, b1x, b1y, dash_near)

  # 2. An opponent close: no time to turn.
  if opp_distance < c.close_opponent_range and can_dash:
    out[:3] = dash[:3]
    return True

  # 3. Turn toward team 0° (turnBodyToPoint aims from the coast point at 1 m beyond it along
  # 0°: at 0° itself), judged after one turn and after a second one.
  turn_toward(heading, forward, speed, c, turn)
  x1, y1, vx1, vy1, h1 = advance(me_x, me_y, me_vx, me_vy, heading, turn, c)
  can_turn = False
  if _within(x1, y1, b1x, b1y, turn_near):
    can_turn = True
    if abs(wrap_angle(forward - h1)) < c.close_heading:
      out[:3] = turn[:3]
      return True
  turn_toward(h1, forward, math.sqrt(vx1 * vx1 + vy1 * vy1), c, other)
  x2, y2, _, _, h2 = advance(x1, y1, vx1, vy1, h1, other, c)
  if _within(x2, y2, b2x, b2y, turn_near):
    can_turn = True
    if abs(wrap_angle(forward - h2)) < c.close_heading:
      out[:3] = turn[:3]
      return True

  # 4. Facing the wrong way: stop against the ball, or brake to turn next cycle.
  if wrong_way and can_collide:
    out[:3] = collide[:3]
    return True
  if wrong_way:
    nx, ny = _dash_to(me_x, me_y, me_vx, me_vy, heading, me_x, me_y, c, other)
    if _within(nx, ny, b2x, b2y, turn_near):
      out[:3] = other[:3]
      return True

  # 5. Whatever worked.
  if can_turn:
    out[:3] = turn[:3]
    return True
  if can_dash:
    out[:3] = dash[:3]
    return True
  return False
