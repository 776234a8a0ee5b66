"""Turning and dashing by the server's rules: one body command a cycle, dashes along the body.

`out` rows are [command, power, direction, neck] as the task takes them; these
functions fill the first three, `look.neck_toward` the fourth.
"""

import math

from keepaway_mj.kernels import kernel
from keepaway_mj.server import DASH, TURN, wrap_angle
from keepaway_mj.skills.motion import (first_speed, rotate, settled, travelled_by_terms,
                                       turn_effect, turn_moment)


@kernel
def turn_toward(heading, angle, speed, c, out):
  """Turns the body toward `angle`, as far as one cycle allows at this speed."""
  out[0], out[1] = TURN, 0.0
  out[2] = turn_moment(wrap_angle(angle - heading), speed, c)


@kernel
def dash_along(heading, vx, vy, distance, c, out):
  """Dashes along the body so that this cycle covers `distance` m (negative: backward), as near
  as full power allows: the framework's `getPowerForDash`, which first caps the wanted
  speed at player_speed_max and then subtracts the speed already along the body."""
  along = vx * math.cos(heading) + vy * math.sin(heading)
  out[0], out[2] = DASH, 0.0
  out[1] = max(-1.0, min(1.0, (min(distance, c.player_speed_max) - along) / c.dash_accel_full))


@kernel
def body_line_tolerance(distance, c):
  """How far off the body line a point may lie before an interception turns toward it:
  predictCommandTurnTowards' dRatioTurn × the kickable radius, the ratio
  intercept_line_factor (0.9) up to hold_range_near, intercept_line_near_factor (2) beyond it
  and intercept_line_far_factor (3) beyond hold_range_far (strictly beyond)."""
  if distance > c.hold_range_far:
    return c.intercept_line_far_factor * c.kickable_radius
  if distance > c.hold_range_near:
    return c.intercept_line_near_factor * c.kickable_radius
  return c.intercept_line_factor * c.kickable_radius


@kernel
def move_to(x, y, vx, vy, heading, tx, ty, intercepting, c, out):
  """One command toward (tx, ty); fills `out`.

  Intercepting (GoToBall): the target is judged from where the player will be next
  cycle; it dashes if the target is within move_angle of the body line or within the
  body-line tolerance of it, backward to a point close behind (within
  intercept_backward_range), else it turns toward the target.

  Otherwise the framework's moveToPos(P, move_angle): the target is judged from where the
  player would coast to a stop.  Within move_angle it dashes; else `directTowards` counts the
  turns it would take (at most move_turn_limit), and with fewer than move_brake_turns it
  turns toward the target as seen from two cycles' coasting, while with more it first brakes
  (a dash to where it stands).
  """
  speed = math.sqrt(vx * vx + vy * vy)
  ahead = (tx - x) * math.cos(heading) + (ty - y) * math.sin(heading)
  if intercepting:
    px, py = x + vx, y + vy
    dx, dy = tx - px, ty - py
    distance = math.sqrt(dx * dx + dy * dy)
    delta = wrap_angle(math.atan2(dy, dx) - heading)
    off_line = distance * abs(math.sin(delta))
    if abs(delta) <= c.move_angle or off_line <= body_line_tolerance(distance, c):
      if abs(delta) <= 0.5 * math.pi or distance <= c.intercept_backward_range:
        dash_along(heading, vx, vy, ahead, c, out)
        return
    turn_toward(heading, math.atan2(dy, dx), speed, c, out)
    return
  final = settled(1.0, c.player_decay)
  aim = math.atan2(ty - (y + vy * final), tx - (x + vx * final))
  delta = wrap_angle(aim - heading)
  if abs(delta) < c.move_angle:
    dash_along(heading, vx, vy, ahead, c, out)
    return
  turns, h, v = 0, heading, speed
  while abs(delta) > c.move_angle and turns < c.move_turn_limit:
    turns += 1
    h = wrap_angle(h + turn_effect(turn_moment(delta, v, c), v, c))
    v *= c.player_decay
    delta = wrap_angle(aim - h)
  if turns >= c.move_brake_turns:
    dash_along(heading, vx, vy, 0.0, c, out)
    return
  two = travelled_by_terms(2, c.player_decay)
  turn_toward(heading, math.atan2(ty - (y + vy * two), tx - (x + vx * two)), speed, c, out)


@kernel
def move_choice(x, y, vx, vy, ux, uy, tx, ty, n, c):
  """predictCommandToMoveToPos(P, n, intercept_backward_range)'s command for a player at (x, y) moving (vx, vy)
  with its body along the unit vector (ux, uy): (TURN, moment) or (DASH, power), both in
  the action's units.  See `move_command`; vectors, not angles, as the interception search
  calls it thousands of times a cycle."""
  decay = c.player_decay
  travelled = travelled_by_terms(min(n, c.intercept_coast_cycles), decay)
  qx, qy = x + vx * travelled, y + vy * travelled
  limit = body_line_tolerance(math.sqrt((tx - x) ** 2 + (ty - y) ** 2), c)
  dx, dy = tx - qx, ty - qy
  gap = math.sqrt(dx * dx + dy * dy)
  speed = math.sqrt(vx * vx + vy * vy)
  behind_far = gap > c.intercept_backward_range
  cross, dot = ux * dy - uy * dx, ux * dx + uy * dy      # gap·sin, gap·cos of the aim off the body
  if abs(cross) > limit or (behind_far and dot < 0.0):
    moment = turn_moment(math.atan2(cross, dot), speed, c)
    if n < c.intercept_backward_cycles and gap < c.intercept_backward_range:
      # A second turn needed too?  Then turning the back to P may do in one.
      u2x, u2y = rotate(ux, uy, turn_effect(moment, speed, c))
      cross2 = u2x * dy - u2y * dx
      if abs(cross2) > limit:
        back = turn_moment(math.atan2(-cross, -dot), speed, c)    # the aim turned 180°
        u3x, u3y = rotate(ux, uy, turn_effect(back, speed, c))
        if abs(u3x * dy - u3y * dx) < c.intercept_line_factor * c.kickable_radius:
          return TURN, back
    return TURN, moment
  along = ux * (tx - x) + uy * (ty - y)
  first = min(first_speed(along, max(n, 1), decay), c.player_speed_max) - (ux * vx + uy * vy)
  return DASH, max(-1.0, min(1.0, first / c.dash_accel_full))


@kernel
def move_command(x, y, vx, vy, heading, tx, ty, n, c, out):
  """predictCommandToMoveToPos(P, n, intercept_backward_range): fills `out` with the turn or the paced dash that
  takes the player to (tx, ty) in `n` cycles.

  It turns while P lies farther off the body line (drawn through where the player coasts
  to in min(n, intercept_coast_cycles) cycles) than `body_line_tolerance`, or lies behind
  and farther than intercept_backward_range; with two or more such turns, a close point
  (n < intercept_backward_cycles, within intercept_backward_range) may instead be
  approached backward after one turn.  Else it dashes (getPowerForDash(P − pos, n): the
  speed that, decaying, covers the along-body distance in n cycles, less the speed it has).
  The framework's move_angle test in that loop never acts (see `framework-skills`: C
  precedence).
  """
  kind, value = move_choice(x, y, vx, vy, math.cos(heading), math.sin(heading), tx, ty, n, c)
  out[0] = kind
  if kind == TURN:
    out[1], out[2] = 0.0, value
  else:
    out[1], out[2] = value, 0.0
