"""Each agent's beliefs, built only from its own observations.

An object last seen `age` cycles ago is extrapolated with the known decay: its
believed velocity is v·decay^age and its position has moved on by the distance
that velocity covers meanwhile.  Confidence fades as confidence_decay^age.  With
full vision every age is 0, so the beliefs are the exact state.
"""

import numpy as np
from numba import njit


@njit(cache=True)
def believe(position, velocity, age, players_from, c, pos_out, vel_out, conf_out):
  """Fills (agents, objects, ...) beliefs from one observation, in place.

  Args:
    position, velocity, age: the observation's arrays.
    players_from: the first player object index (1: object 0 is the ball).
    c: `SkillConstants`.
  """
  agents, objects = age.shape
  for i in range(agents):
    for j in range(objects):
      a = age[i, j]
      if np.isinf(a):
        conf_out[i, j] = 0.0
        pos_out[i, j, 0], pos_out[i, j, 1] = 0.0, 0.0
        vel_out[i, j, 0], vel_out[i, j, 1] = 0.0, 0.0
        continue
      decay, step = (c.ball_decay, c.ball_step) if j < players_from else (c.player_decay,
                                                                          c.player_step)
      fade = decay ** a
      travelled = step * (1.0 - fade) / (1.0 - decay)
      for k in range(2):
        pos_out[i, j, k] = position[i, j, k] + velocity[i, j, k] * travelled
        vel_out[i, j, k] = velocity[i, j, k] * fade
      conf_out[i, j] = c.confidence_decay ** a


class WorldModel:
  """Beliefs of every agent: position, velocity (agents, objects, 2) and confidence.

  The team's kernel refreshes them with `believe` every cycle.
  """

  def __init__(self, agents: int, constants):
    self.c = constants
    self.position = np.zeros((agents, agents + 1, 2))
    self.velocity = np.zeros((agents, agents + 1, 2))
    self.confidence = np.zeros((agents, agents + 1))
