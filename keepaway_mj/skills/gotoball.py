"""GoToBall, and "who gets there first": interception by the player's own commands.

`intercept_ball` is the framework's `predictCommandToInterceptBall`, which GoToBall steers by:
for each coming cycle n the player's own `predictCommandToMoveToPos` commands toward the
ball's position at n are simulated, the first n that brings the ball within kicking range
is the interception, and last cycle's point is kept while it stays good.  `intercept` is
ours, cheaper, for "who gets there first" among teammates (Figure 2): the first t at which
a player's turn-then-dash commands would reach the ball.

When the interception is fewer than 3 cycles away the command comes from the framework's
`interceptClose` instead, if it has one (`predictCommandToInterceptBall`): a dash that
puts the ball in reach next cycle, or a turn toward the team's 0° heading that leaves it
in reach, or a collision with the ball, or a braking dash; see `intercept_close`.
"""

import math

import numpy as np

from keepaway_mj.kernels import kernel
from keepaway_mj.server import wrap_angle
from keepaway_mj.skills.movement import (DASH, TURN, advance, body_line_tolerance, dash_along,
                                         move_to, turn_toward)

# Team-frame 0° in the server's frame.  The framework's left team (the keepers) plays in the
# server's coordinates, the right team (the takers) in them turned 180°; interceptClose wants
# to end facing its team's 0° and prefers the dash target with the larger team-frame x.
KEEPERS_FORWARD, TAKERS_FORWARD = 0.0, math.pi


@kernel
def ball_after(ball_x, ball_y, ball_vx, ball_vy, t, c):
  """Where a free ball will be after `t` cycles (its stored velocity moves it, then decays)."""
  travelled = (1.0 - c.ball_decay ** t) / (1.0 - c.ball_decay)
  return ball_x + ball_vx * travelled, ball_y + ball_vy * travelled


@kernel
def reach_radius(c):
  """Centre distance at which the ball counts as reached: kickable, with a margin for noise."""
  return c.kickable_radius - 0.1 * c.kickable_margin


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
    v = min(v + c.dash_accel_full, c.player_speed_max)
    covered += v
    v *= c.player_decay
    n += 1
    if covered >= need:
      return n
  return limit + 1


@kernel
def intercept(me_x, me_y, me_vx, me_vy, heading, ball_x, ball_y, ball_vx, ball_vy, c,
              horizon=-1):
  """(t, x, y): the earliest cycle t at which the player can have the ball, and where.

  Searches t = 0 .. horizon (default intercept_horizon); returns horizon + 1 and the
  ball's position then if the player cannot make it in time.
  """
  if horizon < 0:
    horizon = c.intercept_horizon
  scratch = np.zeros(4)
  reach = reach_radius(c)
  x, y = ball_x, ball_y
  fade = 1.0
  for t in range(horizon + 1):
    travelled = (1.0 - fade) / (1.0 - c.ball_decay)
    x, y = ball_x + ball_vx * travelled, ball_y + ball_vy * travelled
    # No player covers more than speed_max a cycle: skip what is out of reach outright.
    gap = math.sqrt((x - me_x) ** 2 + (y - me_y) ** 2) - reach
    if gap <= t * c.player_speed_max and cycles_to(me_x, me_y, me_vx, me_vy, heading, x, y, t,
                                                   c, scratch) <= t:
      return t, x, y
    fade *= c.ball_decay
  return horizon + 1, x, y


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
def _collide_with_ball(me_x, me_y, me_vx, me_vy, heading, ball_x, ball_y, ball_vx, ball_vy,
                       forward, c, out):
  """collideWithBall: fills `out` with a turn or dash after which the player touches the ball
  next cycle (both stop dead, and the player can then turn at once); False if there is none.

  It tries only with the ball within its speed plus the player's top speed.  The turn aims at
  one metre toward team-frame 0° from the current position, judged (as turnBodyToPoint does)
  from where the player coasts to; a turn leaves the player coasting, so it touches the ball
  only if the coast does.
  """
  ball_speed = math.sqrt(ball_vx * ball_vx + ball_vy * ball_vy)
  if (me_x - ball_x) ** 2 + (me_y - ball_y) ** 2 > (ball_speed + c.player_speed_max) ** 2:
    return False
  b1x, b1y = ball_x + ball_vx, ball_y + ball_vy
  speed = math.sqrt(me_vx * me_vx + me_vy * me_vy)
  turn_toward(heading, math.atan2(math.sin(forward) - me_vy, math.cos(forward) - me_vx), speed,
              c, out)
  if _within(me_x + me_vx, me_y + me_vy, b1x, b1y, c.touch):
    return True
  nx, ny = _dash_to(me_x, me_y, me_vx, me_vy, heading, b1x, b1y, c, out)
  return _within(nx, ny, b1x, b1y, c.touch)


@kernel
def intercept_close(me_x, me_y, me_vx, me_vy, heading, ball_x, ball_y, ball_vx, ball_vy,
                    forward, opp_distance, c, out):
  """interceptClose: fills `out[:3]` with a command that has the ball in reach within two
  cycles, facing the team's 0° heading `forward` if it can; returns False (the framework's
  CMD_ILLEGAL, `out` untouched) if it has none.

  `opp_distance` is the distance to the nearest opponent believed known.  In the
  framework's order:
    1. a dash along the body to where the body line, from where the player coasts to, meets
       the circle of radius 0.3 + 0.085 + 0.7/6 m round next cycle's ball (the crossing with
       the larger team-frame x first), else a dash straight for the ball; kept if it ends
       within 0.95 × 1.085 m of the ball;
    2. with an opponent within 3 m, that dash;
    3. else a turn toward team 0° that leaves the ball within 0.8 × 1.085 m next cycle, or
       after a second turn the cycle after, taken at once if the body then lies within 25°;
    4. else, facing more than 25° off, collideWithBall, or a braking dash that leaves the
       ball within 0.8 × 1.085 m the cycle after;
    5. else that turn (not within 25°), else that dash.
  Beyond 3 × 1.0 + (1 + 0.94) × 2.7 + 1.085 m (the player's and the ball's top speeds) it has
  none: the framework's branches for that case need the ball within 0.7 × 1.085 m of the
  coasting player in one or two cycles, a collision or one dash to it, which that distance
  rules out.

  Dashes are predicted with the exact power the task carries out (the framework's commands
  go out as whole numbers, ours do not).  The framework's geometry counts a line within
  ~1e-5 m of touching the circle as one crossing and then tries an unset second point; that
  sliver is taken here as two coincident crossings.
  """
  reach_limit = (3.0 * c.player_speed_max + (1.0 + c.ball_decay) * c.ball_speed_max
                 + c.kickable_radius)
  if (me_x - ball_x) ** 2 + (me_y - ball_y) ** 2 > reach_limit ** 2:
    return False
  speed = math.sqrt(me_vx * me_vx + me_vy * me_vy)
  b1x, b1y = ball_x + ball_vx, ball_y + ball_vy
  b2x, b2y = b1x + ball_vx * c.ball_decay, b1y + ball_vy * c.ball_decay
  dash_near = c.close_dash_fraction * c.kickable_radius
  turn_near = c.close_turn_fraction * c.kickable_radius
  wrong_way = abs(wrap_angle(forward - heading)) > c.close_heading

  collide, dash, turn, other = np.zeros(4), np.zeros(4), np.zeros(4), np.zeros(4)
  can_collide = _collide_with_ball(me_x, me_y, me_vx, me_vy, heading, ball_x, ball_y, ball_vx,
                                   ball_vy, forward, c, collide)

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
    # line, |cos| < 1e-4) the larger team-frame y.
    lead = math.cos(heading - forward)
    if abs(lead) < 1e-4:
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


@kernel
def coast(x, y, vx, vy, n, c):
  """Where a player coasting (no dash) will be after `n` cycles."""
  travelled = (1.0 - c.player_decay ** n) / (1.0 - c.player_decay)
  return x + vx * travelled, y + vy * travelled


@kernel
def _move_choice(x, y, vx, vy, ux, uy, tx, ty, n, c):
  """predictCommandToMoveToPos(P, n, 2.5)'s command for a player at (x, y) moving (vx, vy)
  with its body along the unit vector (ux, uy): (TURN, moment) or (DASH, power), both in
  the action's units.  See `move_command`; vectors, not angles, as the interception search
  calls it thousands of times a cycle."""
  decay = c.player_decay
  # `coast` over min(n, 4) cycles, summed term by term: cheaper here than its power.
  q = 1.0
  travelled = 0.0
  for _ in range(min(n, 4)):
    travelled += q
    q *= decay
  qx, qy = x + vx * travelled, y + vy * travelled
  limit = body_line_tolerance(math.sqrt((tx - x) ** 2 + (ty - y) ** 2), c)
  dx, dy = tx - qx, ty - qy
  gap = math.sqrt(dx * dx + dy * dy)
  speed = math.sqrt(vx * vx + vy * vy)
  behind_far = gap > c.intercept_backward_range
  cross, dot = ux * dy - uy * dx, ux * dx + uy * dy      # gap·sin, gap·cos of the aim off the body
  if abs(cross) > limit or (behind_far and dot < 0.0):
    gain = 1.0 + c.turn_inertia * speed
    moment = max(-1.0, min(1.0, math.atan2(cross, dot) * gain / c.turn_full))
    if n < 4 and gap < c.intercept_backward_range:
      # A second turn needed too?  Then turning the back to P may do in one.
      turned = moment * c.turn_full / gain
      cu, su = math.cos(turned), math.sin(turned)
      u2x, u2y = ux * cu - uy * su, ux * su + uy * cu
      cross2 = u2x * dy - u2y * dx
      if abs(cross2) > limit:
        back_aim = math.atan2(-cross, -dot)             # the aim turned 180°, off the body
        back = max(-1.0, min(1.0, back_aim * gain / c.turn_full))
        turned = back * c.turn_full / gain
        cu, su = math.cos(turned), math.sin(turned)
        u3x, u3y = ux * cu - uy * su, ux * su + uy * cu
        if abs(u3x * dy - u3y * dx) < c.intercept_line_factor * c.kickable_radius:
          return TURN, back
    return TURN, moment
  along = ux * (tx - x) + uy * (ty - y)
  first = along * (1.0 - decay) / (1.0 - decay ** max(n, 1))
  first = min(first, c.player_speed_max) - (ux * vx + uy * vy)
  return DASH, max(-1.0, min(1.0, first / c.dash_accel_full))


@kernel
def move_command(x, y, vx, vy, heading, tx, ty, n, c, out):
  """predictCommandToMoveToPos(P, n, 2.5): fills `out` with the turn or the paced dash that
  takes the player to (tx, ty) in `n` cycles.

  It turns while P lies farther off the body line (drawn through where the player coasts
  to in min(n, 4) cycles) than 0.9 × the kickable radius (2× beyond 10 m, 3× beyond 20 m),
  or lies behind and farther than 2.5 m; with two or more such turns, a close point (n < 4,
  within 2.5 m) may instead be approached backward after one turn.  Else it dashes
  (getPowerForDash(P − pos, n): the speed that, decaying, covers the along-body distance in
  n cycles, less the speed it has).  The framework's 7° test in that loop never acts (see
  `framework-skills`: C precedence).
  """
  kind, value = _move_choice(x, y, vx, vy, math.cos(heading), math.sin(heading), tx, ty, n, c)
  out[0] = kind
  if kind == TURN:
    out[1], out[2] = 0.0, value
  else:
    out[1], out[2] = value, 0.0


@kernel
def intercept_command(t, x, y, me_x, me_y, me_vx, me_vy, heading, ball_x, ball_y, ball_vx,
                      ball_vy, forward, opp_distance, c, out):
  """Fills `out` with the command toward interception (t, x, y): interceptClose's when it is
  fewer than 3 cycles away and it has one (`intercept_close`'s arguments); else, already
  coasting to within 0.5 m of the point, a turn toward the team's 0°; else
  predictCommandToMoveToPos's, paced to arrive at cycle t."""
  if t < c.close_intercept_cycles and intercept_close(
      me_x, me_y, me_vx, me_vy, heading, ball_x, ball_y, ball_vx, ball_vy, forward,
      opp_distance, c, out):
    return
  qx, qy = coast(me_x, me_y, me_vx, me_vy, min(t, 4), c)
  if (qx - x) ** 2 + (qy - y) ** 2 < c.intercept_settle ** 2:
    # turnBodyToPoint(pos + pol(1, 0°)), aimed from where the body will be next cycle.
    turn_toward(heading, math.atan2(math.sin(forward) - me_vy, math.cos(forward) - me_vx),
                math.sqrt(me_vx * me_vx + me_vy * me_vy), c, out)
    return
  move_command(me_x, me_y, me_vx, me_vy, heading, x, y, t, c, out)


@kernel
def intercept_ball(me_x, me_y, me_vx, me_vy, heading, ball_x, ball_y, ball_vx, ball_vy, chase,
                   c):
  """(n, x, y): the framework's `predictCommandToInterceptBall` choice of where to meet the ball.

  For each coming cycle n the player's own `move_command`s toward the ball's position
  B_n are simulated; the first n that brings B_n within kicking range is the first
  interception.  To keep its aim steady the framework then prefers the n whose B_n lies
  within 1 m of last cycle's point, if the ball is reached there with a margin (0.7 ×
  kickable) and still moves faster than 0.6 m/cycle, unless the safest later point it
  also tracks comes more than 2 cycles after it.  `chase` is the player's memory: last
  point (x, y) and the cycles since the last call; the point is forgotten after 2 cycles
  without one.  Only the cycles that can change the answer are simulated.
  """
  unknown = -1000
  if chase[2] > 2.0:
    chase[0], chase[1] = math.nan, math.nan
  chase[2] = 0.0
  old_x, old_y = chase[0], chase[1]
  has_old = not math.isnan(old_x)
  reach = c.kickable_radius
  dash_reach = c.dash_accel_full / (1.0 - c.player_decay)
  first = i_min = 100
  i_old = unknown
  d_old, d_best = 100.0, 10.0
  prev_x, prev_y = ball_x, ball_y
  fade = 1.0
  n = 0
  while n <= c.intercept_horizon and n <= first + 20 and abs(prev_x) <= c.pitch_half_length and (
      abs(prev_y) <= c.pitch_half_width):
    travelled = (1.0 - fade) / (1.0 - c.ball_decay)
    bx, by = ball_x + ball_vx * travelled, ball_y + ball_vy * travelled
    if n == 0:
      bvx, bvy = ball_vx, ball_vy
    else:
      bvx, bvy = bx - prev_x, by - prev_y
    prev_x, prev_y = bx, by
    fade *= c.ball_decay
    px, py = coast(me_x, me_y, me_vx, me_vy, min(n, 4), c)
    if math.sqrt((px - bx) ** 2 + (py - by) ** 2) / c.player_speed_max > n + reach:
      n += 1
      continue
    # Past the first interception only the old point's window and the safer points matter.
    near_old = has_old and math.sqrt((bx - old_x) ** 2 + (by - old_y) ** 2) < min(1.0, d_old) and (
        bvx * bvx + bvy * bvy > 0.36)
    safer = d_best > 0.5 * reach and (n <= i_min + 3 or n <= i_old + 3)
    if first < 100 and not near_old and not safer:
      n += 1
      continue
    x, y, vx, vy = me_x, me_y, me_vx, me_vy
    ux, uy = math.cos(heading), math.sin(heading)
    hopeless = False
    for i in range(n):
      # `advance` with the body as a unit vector, as `_move_choice` takes it.
      kind, value = _move_choice(x, y, vx, vy, ux, uy, bx, by, n - i, c)
      if kind == TURN:
        turned = value * c.turn_full / (1.0 + c.turn_inertia * math.sqrt(vx * vx + vy * vy))
        cu, su = math.cos(turned), math.sin(turned)
        ux, uy = ux * cu - uy * su, ux * su + uy * cu
      else:
        a = value * c.dash_accel_full
        vx, vy = vx + a * ux, vy + a * uy
        speed = math.sqrt(vx * vx + vy * vy)
        if speed > c.player_speed_max:
          vx, vy = vx * c.player_speed_max / speed, vy * c.player_speed_max / speed
      x, y = x + vx, y + vy
      vx, vy = vx * c.player_decay, vy * c.player_decay
      if kind == TURN and i + 1 < n:
        # A turn costs a cycle of running: stop once even straight full dashes from here
        # (each moves the player at most dash_accel / (1 − decay) from its coasting path)
        # could not bring B_n within reach.  It changes nothing but the time taken.
        left = n - i - 1
        ex, ey = coast(x, y, vx, vy, left, c)
        if math.sqrt((ex - bx) ** 2 + (ey - by) ** 2) - left * dash_reach > reach + 1e-9:
          hopeless = True
          break
    d = math.inf if hopeless else math.sqrt((x - bx) ** 2 + (y - by) ** 2)
    if d < reach:
      if i_min == 100:
        first = i_min = n
      if near_old and d < 0.7 * reach:
        i_old, d_best = n, d
        d_old = math.sqrt((bx - old_x) ** 2 + (by - old_y) ** 2)
      elif d < d_best and safer:
        i_min, d_best = n, d
        if i_old == n - 1:
          i_old = n
    n += 1
  chosen = i_old if (i_old != unknown and not i_min > i_old + 2) else first
  x, y = ball_after(ball_x, ball_y, ball_vx, ball_vy, chosen, c)
  chase[0], chase[1] = x, y
  return chosen, x, y


@kernel
def go_to_ball(me_x, me_y, me_vx, me_vy, heading, ball_x, ball_y, ball_vx, ball_vy, forward,
               opp_distance, chase, c, out):
  """Fills `out` with the command toward the interception point; returns the cycles it needs.

  `forward` is the team's 0° heading (`KEEPERS_FORWARD` or `TAKERS_FORWARD`),
  `opp_distance` the distance to the nearest known opponent, both for `intercept_close`,
  and `chase` the player's interception memory (`intercept_ball`).
  """
  t, x, y = intercept_ball(me_x, me_y, me_vx, me_vy, heading, ball_x, ball_y, ball_vx, ball_vy,
                           chase, c)
  intercept_command(t, x, y, me_x, me_y, me_vx, me_vy, heading, ball_x, ball_y, ball_vx, ball_vy,
                    forward, opp_distance, c, out)
  return t
