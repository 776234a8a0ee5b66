"""The soccer server's formulas as small numba functions, shared by the task and the skills.

The numbers live in `params`; these take them as arguments, as every kernel does.
"""

import math

from keepaway_mj.kernels import kernel

# The body commands, as the task's action takes them and the skills' command rows hold them.
NONE, DASH, TURN, KICK = 0, 1, 2, 3
COMMANDS = ("none", "dash", "turn", "kick")


@kernel
def wrap_angle(a):
  """Wraps an angle to [-pi, pi)."""
  return (a + math.pi) % (2.0 * math.pi) - math.pi


@kernel
def clip_norm(x, y, limit):
  """Scales the vector (x, y) down to norm `limit` if it is longer."""
  norm = math.sqrt(x * x + y * y)
  if norm <= limit:
    return x, y
  return x * limit / norm, y * limit / norm


@kernel
def turn_angle(moment, speed, inertia):
  """The server's turn law: radians a turn of `moment` radians gives at stored speed `speed`."""
  return moment / (1.0 + inertia * speed)


@kernel
def kick_effectiveness(distance, angle, touch, margin, dir_weight, dist_weight):
  """The server's kick factor f = 1 − w_dir·|angle|/π − w_dist·gap/margin, in [0.5, 1].

  Args:
    distance: centre-to-centre player–ball distance, m (within the kickable radius).
    angle: ball direction relative to the body heading, radians.
    touch: centre distance of a touching player and ball, m.
    margin: the kickable margin beyond touching, m.
    dir_weight, dist_weight: effectiveness lost at 180° and at the kickable edge.
  """
  gap = max(distance - touch, 0.0)
  return 1.0 - dir_weight * abs(angle) / math.pi - dist_weight * gap / margin
