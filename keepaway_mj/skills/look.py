"""Where an agent looks: the neck command that points body + neck at a direction.

After the framework: a player going for the ball looks at the ball, a keeper getting
open looks at the region's centre, and a player that has lost the ball aligns its
neck with its body while the body turns to search.  A keeper with the ball in reach
sees it anyway (everything within the visible distance is sensed), so its neck scans
the players instead, looking at the one seen longest ago; the limited vision's cone
would otherwise never show it the takers behind its back.
"""

import math

from keepaway_mj.kernels import kernel
from keepaway_mj.server import TURN, wrap_angle
from keepaway_mj.skills.motion import turn_effect, turn_moment


@kernel
def _neck_to(want, neck, c, out):
  """Sets out[3], the turn_neck (clipped to one cycle's) from `neck` toward `want`."""
  out[3] = max(-1.0, min(1.0, (want - neck) / c.turn_full))


@kernel
def neck_toward(heading, neck, speed, angle, c, out):
  """Sets out[3], the turn_neck that points body + neck at `angle` after this cycle's body turn."""
  if out[0] == TURN:
    heading = heading + turn_effect(out[2], speed, c)
  _neck_to(max(-c.neck_max, min(c.neck_max, wrap_angle(angle - heading))), neck, c, out)


@kernel
def scan_neck(me, pos, conf, heading, neck, speed, c, out):
  """Sets out[3] to look at the player (not `me`) seen longest ago, or, if one was never seen
  (or forgotten), to swing the neck to its other limit, sweeping body ± (90° + half the cone)."""
  oldest, least = -1, math.inf
  for j in range(1, pos.shape[0]):
    if j != me and conf[j] < least:
      oldest, least = j, conf[j]
  if oldest < 0:
    return
  if least > 0.0:
    neck_toward(heading, neck, speed, math.atan2(pos[oldest, 1] - pos[me, 1],
                                                 pos[oldest, 0] - pos[me, 0]), c, out)
  else:
    _neck_to(-c.neck_max if neck >= 0.0 else c.neck_max, neck, c, out)


@kernel
def align_neck(neck, c, out):
  """Sets out[3] to bring the neck back in line with the body."""
  out[3] = max(-1.0, min(1.0, -neck / c.turn_full))


@kernel
def search_ball(heading, speed, c, out):
  """Turns the body a quarter circle with the neck aligned: a 90° cone sweeps the field in four."""
  out[0], out[1] = TURN, 0.0
  out[2] = turn_moment(0.5 * math.pi, speed, c)
