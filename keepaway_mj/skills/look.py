"""Where an agent looks: at the ball, or at what it has lost, the ball first."""

import math

from numba import njit


@njit(cache=True)
def look_angle(me, pos, conf, heading, c):
  """The direction (radians) agent object `me` should face this cycle.

  A lost ball (confidence below lost_confidence) is looked for where it is believed
  to be, or by turning a quarter circle if it was never seen; otherwise the agent
  looks at the least certain other object if that one is lost, and at the ball if not.
  """
  mx, my = pos[me, 0], pos[me, 1]
  target = 0
  if conf[0] >= c.lost_confidence:
    worst = c.lost_confidence
    for j in range(1, pos.shape[0]):
      if j != me and conf[j] < worst:
        target, worst = j, conf[j]
  if conf[target] == 0.0:
    return heading + math.pi / 2
  return math.atan2(pos[target, 1] - my, pos[target, 0] - mx)
