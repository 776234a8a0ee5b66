"""Each agent's beliefs, built only from its own observations and its own commands.

After the framework's world model: an object seen this cycle is believed where it
was seen; one not seen is dead-reckoned from the belief of the cycle before (its
stored velocity moves it, then decays), and the ball also gets the agent's own kick
of last cycle, which the agent knows.  The agent's own state comes from sense_body
every cycle.  Confidence is 1 − age/100 (age in cycles since last seen).  With full
vision everything is seen every cycle, so the beliefs are the exact state.
"""

import math

import numpy as np
from numba import njit

from keepaway_mj import server
from keepaway_mj.skills.kicking import kick_gain
from keepaway_mj.skills.movement import KICK


@njit(cache=True)
def update(visible, obs_pos, obs_vel, age, kicked, c, pos, vel, conf):
  """Advances every agent's beliefs (agents, objects, ...) by one cycle, in place.

  Args:
    visible, obs_pos, obs_vel, age: the observation's arrays.
    kicked: (agents, 2) each agent's own kick acceleration of last cycle (m/cycle²).
    bundle: `constants.make()`'s array.
  """
  agents, objects = age.shape
  for i in range(agents):
    for j in range(objects):
      if visible[i, j]:
        for k in range(2):
          pos[i, j, k], vel[i, j, k] = obs_pos[i, j, k], obs_vel[i, j, k]
      elif math.isinf(age[i, j]):
        for k in range(2):
          pos[i, j, k], vel[i, j, k] = 0.0, 0.0
      else:
        decay = c.player_decay
        if j == 0:
          decay = c.ball_decay
          vx, vy = server.clip_norm(vel[i, 0, 0] + kicked[i, 0], vel[i, 0, 1] + kicked[i, 1],
                                    c.ball_speed_max)
          vel[i, 0, 0], vel[i, 0, 1] = vx, vy
        for k in range(2):
          pos[i, j, k] += vel[i, j, k]
          vel[i, j, k] *= decay
      conf[i, j] = max(0.0, 1.0 - age[i, j] / c.confidence_cycles)


@njit(cache=True)
def own_kick(me, pos, heading, row, c, kicked_out):
  """Stores the ball acceleration agent object `me`'s command `row` gives, as it believes."""
  kicked_out[0], kicked_out[1] = 0.0, 0.0
  if row[0] != KICK:
    return
  dx, dy = pos[0, 0] - pos[me, 0], pos[0, 1] - pos[me, 1]
  if dx * dx + dy * dy > c.kickable_radius ** 2:
    return
  a = row[1] * kick_gain(pos[me, 0], pos[me, 1], heading, pos[0, 0], pos[0, 1], c)
  angle = heading + row[2] * math.pi
  kicked_out[0], kicked_out[1] = a * math.cos(angle), a * math.sin(angle)


class WorldModel:
  """Beliefs of every agent: position, velocity (agents, objects, 2) and confidence."""

  def __init__(self, agents: int):
    self.position = np.zeros((agents, agents + 1, 2))
    self.velocity = np.zeros((agents, agents + 1, 2))
    self.confidence = np.zeros((agents, agents + 1))
    self.kicked = np.zeros((agents, 2))

  def reset(self) -> None:
    """Forgets everything, for a new episode."""
    self.position[:] = 0.0
    self.velocity[:] = 0.0
    self.confidence[:] = 0.0
    self.kicked[:] = 0.0
