"""Where an agent looks: at the ball, or at what it has lost, the ball first."""

import math

from numba import njit


@njit(cache=True)
def look_angle(me, pos, conf, heading, c):
  """The direction (radians) agent object `me` should face this cycle.

  A lost ball (confidence below lost_confidence) is searched for by turning a quarter
  circle a cycle, so a 90° cone sweeps the field in four; its extrapolated position
  is no guide by then.  Otherwise the agent looks at the least certain other object
  if that one is lost, and at the ball if not.
  """
  if conf[0] < c.lost_confidence:
    return heading + math.pi / 2
  target, worst = 0, c.lost_confidence
  for j in range(1, pos.shape[0]):
    if j != me and conf[j] < worst:
      target, worst = j, conf[j]
  return math.atan2(pos[target, 1] - pos[me, 1], pos[target, 0] - pos[me, 0])
