"""The one predictive model: the server's cycle without noise, as the skills foresee it.

A cycle moves a body by its stored velocity and then multiplies that by the decay, after
a dash (accelerate along the body, then the speed cap) or a turn (the server's turn law)
has acted.  Every prediction in the skills and the world model is made from these; the
task carries out the same law with noise (`tasks/actuation.py`, sharing `server.turn_angle`),
and `tests/test_prediction.py` checks that the two agree cycle for cycle with noise off.

Each series has the one form its callers have always summed it in, so the numbers stay
bit for bit what they were: a power for `free_path`, term by term for
`travelled_by_terms` (cheaper than the power for the few cycles it serves).
"""

import math

import numpy as np

from keepaway_mj.kernels import kernel
from keepaway_mj.server import DASH, TURN, clip_norm, turn_angle, wrap_angle


@kernel
def turn_effect(direction, speed, c):
  """Radians a turn command `direction` (×180°) turns a player with stored speed `speed`."""
  return turn_angle(direction * c.turn_full, speed, c.turn_inertia)


@kernel
def turn_moment(angle, speed, c):
  """The turn command (±1, clipped) that turns a player at stored speed `speed` by `angle`."""
  return max(-1.0, min(1.0, angle * (1.0 + c.turn_inertia * speed) / c.turn_full))


@kernel
def rotate(ux, uy, angle):
  """The vector (ux, uy) turned by `angle`."""
  cu, su = math.cos(angle), math.sin(angle)
  return ux * cu - uy * su, ux * su + uy * cu


@kernel
def dash_step(vx, vy, ux, uy, power, c):
  """A player's velocity after a dash of `power` along the unit vector (ux, uy): the
  acceleration added, then the speed cap."""
  a = power * c.dash_accel_full
  return clip_norm(vx + a * ux, vy + a * uy, c.player_speed_max)


@kernel
def dash_speed(v, c):
  """The speed along the body after a full dash along it, from speed `v` along it."""
  return min(v + c.dash_accel_full, c.player_speed_max)


@kernel
def drift(x, y, vx, vy, decay):
  """One cycle of motion: the stored velocity moves the body, then decays."""
  return x + vx, y + vy, vx * decay, vy * decay


@kernel
def advance(x, y, vx, vy, heading, out, c):
  """The player's own state after carrying out command row `out`: (x, y, vx, vy, heading)."""
  if out[0] == TURN:
    heading = wrap_angle(heading + turn_effect(out[2], math.sqrt(vx * vx + vy * vy), c))
  elif out[0] == DASH:
    vx, vy = dash_step(vx, vy, math.cos(heading), math.sin(heading), out[1], c)
  x, y, vx, vy = drift(x, y, vx, vy, c.player_decay)
  return x, y, vx, vy, heading


@kernel
def advance_along(x, y, vx, vy, ux, uy, kind, value, c):
  """`advance` with the body as the unit vector (ux, uy) and the command as (kind, value),
  a turn's moment or a dash's power: (x, y, vx, vy, ux, uy).  The interception search
  runs it thousands of times a cycle, and vectors spare it the angles."""
  if kind == TURN:
    ux, uy = rotate(ux, uy, turn_effect(value, math.sqrt(vx * vx + vy * vy), c))
  elif kind == DASH:
    vx, vy = dash_step(vx, vy, ux, uy, value, c)
  x, y, vx, vy = drift(x, y, vx, vy, c.player_decay)
  return x, y, vx, vy, ux, uy


@kernel
def travelled(fade, decay):
  """Distance per unit of starting speed a body covers while its speed fades to `fade` times
  the start: the decay series 1 + decay + decay² + ..., summed in closed form."""
  return (1.0 - fade) / (1.0 - decay)


@kernel
def travelled_by_terms(n, decay):
  """`travelled` over `n` cycles, summed term by term."""
  q = 1.0
  total = 0.0
  for _ in range(n):
    total += q
    q *= decay
  return total


@kernel
def settled(speed, decay):
  """How far a body moving at `speed` goes before it stops: the whole decay series."""
  return speed / (1.0 - decay)


@kernel
def free_path(x, y, vx, vy, fade, decay):
  """Where a body left alone is once its speed has faded to `fade` times the start."""
  along = travelled(fade, decay)
  return x + vx * along, y + vy * along


@kernel
def ball_after(ball_x, ball_y, ball_vx, ball_vy, t, c):
  """Where a free ball will be after `t` cycles."""
  return free_path(ball_x, ball_y, ball_vx, ball_vy, c.ball_decay ** t, c.ball_decay)


@kernel
def coast(x, y, vx, vy, n, c):
  """Where a player coasting (no dash) will be after `n` cycles."""
  return free_path(x, y, vx, vy, c.player_decay ** n, c.player_decay)


@kernel
def start_speed(distance, end_speed, decay):
  """The speed at which a body, decaying, covers `distance` before it slows to `end_speed`."""
  return end_speed + distance * (1.0 - decay)


@kernel
def kick_speed_to_travel(distance, end_speed, decay):
  """The framework's `getKickSpeedToTravel`: the number of cycles n of the geometric series
  from `end_speed` up by 1/decay whose sum is `distance`, rounded to a whole number (`rint`),
  then end_speed / decay^n.  (`start_speed` is the exact speed; this one is within the
  rounding of it.)"""
  ratio = 1.0 / decay
  cycles = math.log(distance * (ratio - 1.0) / end_speed + 1.0) / math.log(ratio)
  return end_speed * ratio ** np.rint(cycles)


@kernel
def first_speed(distance, n, decay):
  """The speed at which a body, decaying, covers `distance` in exactly `n` cycles."""
  return distance * (1.0 - decay) / (1.0 - decay ** n)
