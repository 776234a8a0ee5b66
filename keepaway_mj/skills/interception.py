"""Where and when a player meets the ball, by its own commands.

`intercept_ball` is the framework's `predictCommandToInterceptBall`, which GoToBall steers by:
for each coming cycle n the player's own `predictCommandToMoveToPos` commands toward the
ball's position at n are simulated, the first n that brings the ball within kicking range
is the interception, and last cycle's point is kept while it stays good.  `intercept` is
ours, cheaper, for "who gets there first" among teammates (Figure 2): the first t at which
a player's turn-then-dash commands would reach the ball.
"""

import math

import numpy as np

from keepaway_mj.kernels import kernel
from keepaway_mj.server import TURN
from keepaway_mj.skills.motion import (advance, advance_along, ball_after, coast, dash_speed,
                                       free_path, settled)
from keepaway_mj.skills.movement import move_choice, move_to

# The framework's starting values for its search: no interception found yet (more cycles
# than any horizon), no point kept, and distances larger than any it compares them with.
NOT_FOUND, UNKNOWN = 100, -1000
FAR, BEST_START = 100.0, 10.0
# A cut that only saves time stops a hair beyond the reach, so rounding never drops a
# point the full simulation would reach.
CUT_SLACK = 1e-9


@kernel
def reach_radius(c):
  """Centre distance at which the ball counts as reached: kickable, less reach_margin_share
  of the kickable margin kept in hand against noise."""
  return c.kickable_radius - c.reach_margin_share * c.kickable_margin


@kernel
def cycles_to(x, y, vx, vy, heading, tx, ty, limit, c, scratch):
  """Cycles the player needs to bring (tx, ty) within reach by its own commands; `limit` + 1 if
  it needs more than `limit`.

  The turns are simulated with moveToPos's own rule; once it would dash, the rest is a
  straight dash along the body, whose distance after m cycles is summed directly.
  """
  reach = reach_radius(c)
  n = 0
  while True:
    if (tx - x) ** 2 + (ty - y) ** 2 <= reach * reach:
      return n
    if n >= limit:
      return limit + 1
    move_to(x, y, vx, vy, heading, tx, ty, True, c, scratch)
    if scratch[0] != TURN:
      break
    x, y, vx, vy, heading = advance(x, y, vx, vy, heading, scratch, c)
    n += 1
  # Dashing along the body (backward if the point is behind): how far must it go?
  ux, uy = math.cos(heading), math.sin(heading)
  ahead = (tx - x) * ux + (ty - y) * uy
  side = abs((tx - x) * uy - (ty - y) * ux)
  need = abs(ahead) - math.sqrt(max(reach * reach - side * side, 0.0))
  sign = 1.0 if ahead >= 0.0 else -1.0
  v = sign * (vx * ux + vy * uy)
  covered = 0.0
  while n < limit:
    v = dash_speed(v, c)
    covered += v
    v *= c.player_decay
    n += 1
    if covered >= need:
      return n
  return limit + 1


@kernel
def intercept(me, pos, vel, heading, c, horizon=-1):
  """(t, x, y): the earliest cycle t at which object `me` (of the belief arrays `pos`, `vel`),
  its body facing `heading`, can have the ball, and where.

  Searches t = 0 .. horizon (default intercept_horizon); returns horizon + 1 and the
  ball's position then if the player cannot make it in time.
  """
  if horizon < 0:
    horizon = c.intercept_horizon
  scratch = np.zeros(4)
  reach = reach_radius(c)
  me_x, me_y = pos[me, 0], pos[me, 1]
  x, y = pos[0, 0], pos[0, 1]
  fade = 1.0
  for t in range(horizon + 1):
    x, y = free_path(pos[0, 0], pos[0, 1], vel[0, 0], vel[0, 1], fade, c.ball_decay)
    # No player covers more than speed_max a cycle: skip what is out of reach outright.
    gap = math.sqrt((x - me_x) ** 2 + (y - me_y) ** 2) - reach
    if gap <= t * c.player_speed_max and cycles_to(me_x, me_y, vel[me, 0], vel[me, 1], heading, x,
                                                   y, t, c, scratch) <= t:
      return t, x, y
    fade *= c.ball_decay
  return horizon + 1, x, y


@kernel
def intercept_ball(me, pos, vel, heading, chase, c):
  """(n, x, y): the framework's `predictCommandToInterceptBall` choice of where object `me`
  meets the ball.

  For each coming cycle n the player's own `move_command`s toward the ball's position
  B_n are simulated; the first n that brings B_n within kicking range is the first
  interception.  To keep its aim steady the framework then prefers the n whose B_n lies
  within intercept_keep_distance of last cycle's point, if the ball is reached there with
  a margin (intercept_keep_margin × kickable) and still moves faster than
  intercept_keep_speed, unless the safest later point it also tracks comes more than
  intercept_switch_cycles after it.  `chase` is the player's memory: last point (x, y)
  and the cycles since the last call; the point is forgotten after
  intercept_forget_cycles without one.  Only the cycles that can change the answer are
  simulated.
  """
  if chase[2] > c.intercept_forget_cycles:
    chase[0], chase[1] = math.nan, math.nan
  chase[2] = 0.0
  old_x, old_y = chase[0], chase[1]
  has_old = not math.isnan(old_x)
  me_x, me_y, me_vx, me_vy = pos[me, 0], pos[me, 1], vel[me, 0], vel[me, 1]
  ball_x, ball_y, ball_vx, ball_vy = pos[0, 0], pos[0, 1], vel[0, 0], vel[0, 1]
  reach = c.kickable_radius
  dash_reach = settled(c.dash_accel_full, c.player_decay)
  first = i_min = NOT_FOUND
  i_old = UNKNOWN
  d_old, d_best = FAR, BEST_START
  prev_x, prev_y = ball_x, ball_y
  fade = 1.0
  n = 0
  while n <= c.intercept_horizon and n <= first + c.intercept_window and (
      abs(prev_x) <= c.pitch_half_length and abs(prev_y) <= c.pitch_half_width):
    bx, by = free_path(ball_x, ball_y, ball_vx, ball_vy, fade, c.ball_decay)
    if n == 0:
      bvx, bvy = ball_vx, ball_vy
    else:
      bvx, bvy = bx - prev_x, by - prev_y
    prev_x, prev_y = bx, by
    fade *= c.ball_decay
    px, py = coast(me_x, me_y, me_vx, me_vy, min(n, c.intercept_coast_cycles), c)
    if math.sqrt((px - bx) ** 2 + (py - by) ** 2) / c.player_speed_max > n + reach:
      n += 1
      continue
    # Past the first interception only the old point's window and the safer points matter.
    near_old = has_old and math.sqrt((bx - old_x) ** 2 + (by - old_y) ** 2) < min(
        c.intercept_keep_distance, d_old) and bvx * bvx + bvy * bvy > c.intercept_keep_speed ** 2
    safer = d_best > c.intercept_safe_margin * reach and (
        n <= i_min + c.intercept_safe_window or n <= i_old + c.intercept_safe_window)
    if first < NOT_FOUND and not near_old and not safer:
      n += 1
      continue
    x, y, vx, vy = me_x, me_y, me_vx, me_vy
    ux, uy = math.cos(heading), math.sin(heading)
    hopeless = False
    for i in range(n):
      kind, value = move_choice(x, y, vx, vy, ux, uy, bx, by, n - i, c)
      x, y, vx, vy, ux, uy = advance_along(x, y, vx, vy, ux, uy, kind, value, c)
      if kind == TURN and i + 1 < n:
        # A turn costs a cycle of running: stop once even straight full dashes from here
        # (each moves the player at most `dash_reach` from its coasting path) could not
        # bring B_n within reach.  It changes nothing but the time taken.
        left = n - i - 1
        ex, ey = coast(x, y, vx, vy, left, c)
        if math.sqrt((ex - bx) ** 2 + (ey - by) ** 2) - left * dash_reach > reach + CUT_SLACK:
          hopeless = True
          break
    d = math.inf if hopeless else math.sqrt((x - bx) ** 2 + (y - by) ** 2)
    if d < reach:
      if i_min == NOT_FOUND:
        first = i_min = n
      if near_old and d < c.intercept_keep_margin * reach:
        i_old, d_best = n, d
        d_old = math.sqrt((bx - old_x) ** 2 + (by - old_y) ** 2)
      elif d < d_best and safer:
        i_min, d_best = n, d
        if i_old == n - 1:
          i_old = n
    n += 1
  keep = i_old != UNKNOWN and not i_min > i_old + c.intercept_switch_cycles
  chosen = i_old if keep else first
  x, y = ball_after(ball_x, ball_y, ball_vx, ball_vy, chosen, c)
  chase[0], chase[1] = x, y
  return chosen, x, y
