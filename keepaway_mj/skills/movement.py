"""Turning and dashing by the server's rules: one body command a cycle, dashes along the body.

`out` rows are [command, power, direction, neck] as the task takes them; these
functions fill the first three, `look.neck_toward` the fourth.
"""

import math

from keepaway_mj.kernels import kernel
from keepaway_mj.server import wrap_angle

NONE, DASH, TURN, KICK = 0.0, 1.0, 2.0, 3.0


@kernel
def turn_effect(direction, speed, c):
  """Radians a turn command `direction` (×180°) turns a player with stored speed `speed`."""
  return direction * c.turn_full / (1.0 + c.turn_inertia * speed)


@kernel
def turn_toward(heading, angle, speed, c, out):
  """Turns the body toward `angle`, as far as one cycle allows at this speed."""
  moment = wrap_angle(angle - heading) * (1.0 + c.turn_inertia * speed)
  out[0], out[1] = TURN, 0.0
  out[2] = max(-1.0, min(1.0, moment / c.turn_full))


@kernel
def dash_along(heading, vx, vy, distance, c, out):
  """Dashes along the body so that this cycle covers `distance` m (negative: backward), as near
  as full power allows."""
  along = vx * math.cos(heading) + vy * math.sin(heading)
  out[0], out[2] = DASH, 0.0
  out[1] = max(-1.0, min(1.0, (distance - along) / c.dash_accel_full))


@kernel
def body_line_tolerance(distance, c):
  """How far off the body line a point may lie before an interception turns toward it:
  0.9 × the kickable radius, doubled beyond 10 m and tripled beyond 20 m (strictly beyond, as
  `predictCommandTurnTowards` has it)."""
  tol = c.intercept_line_factor * c.kickable_radius
  if distance > c.hold_range_far:
    return 3.0 * tol
  if distance > c.hold_range_near:
    return 2.0 * tol
  return tol


@kernel
def move_to(x, y, vx, vy, heading, tx, ty, intercepting, c, out):
  """One command toward (tx, ty); fills `out`.

  Intercepting (GoToBall): the target is judged from where the player will be next
  cycle; it dashes if the target is within 7° of the body line or within the body-line
  tolerance of it, backward to a point close behind, else it turns toward the target.

  Otherwise the framework's moveToPos(P, 7°): the target is judged from where the player
  would coast to a stop.  Within 7° it dashes; else `directTowards` counts the turns it
  would take, and with one or two it turns toward the target as seen from two cycles'
  coasting, while with three or more it first brakes (a dash to where it stands).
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
  final = 1.0 / (1.0 - c.player_decay)
  aim = math.atan2(ty - (y + vy * final), tx - (x + vx * final))
  delta = wrap_angle(aim - heading)
  if abs(delta) < c.move_angle:
    dash_along(heading, vx, vy, ahead, c, out)
    return
  turns, h, v = 0, heading, speed
  while abs(delta) > c.move_angle and turns < 5:
    turns += 1
    h = wrap_angle(h + turn_effect(max(-1.0, min(1.0, delta * (1.0 + c.turn_inertia * v)
                                                  / c.turn_full)), v, c))
    v *= c.player_decay
    delta = wrap_angle(aim - h)
  if turns >= 3:
    dash_along(heading, vx, vy, 0.0, c, out)
    return
  two = 1.0 + c.player_decay
  turn_toward(heading, math.atan2(ty - (y + vy * two), tx - (x + vx * two)), speed, c, out)


@kernel
def advance(x, y, vx, vy, heading, out, c):
  """The player's own state after carrying out `out`, without noise: (x, y, vx, vy, heading)."""
  if out[0] == TURN:
    heading = wrap_angle(heading + turn_effect(out[2], math.sqrt(vx * vx + vy * vy), c))
  elif out[0] == DASH:
    a = out[1] * c.dash_accel_full
    vx, vy = vx + a * math.cos(heading), vy + a * math.sin(heading)
    speed = math.sqrt(vx * vx + vy * vy)
    if speed > c.player_speed_max:
      vx, vy = vx * c.player_speed_max / speed, vy * c.player_speed_max / speed
  x, y = x + vx, y + vy
  return x, y, vx * c.player_decay, vy * c.player_decay, heading
