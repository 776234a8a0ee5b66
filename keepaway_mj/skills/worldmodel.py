"""Each agent's beliefs, built only from its own observations and its own commands.

After the framework's world model: an object seen this cycle is believed where it
was seen (a seen ball's velocity averaged with the prediction when they agree); one not seen is dead-reckoned from the belief of the cycle before (its
stored velocity moves it, then decays), and the ball also gets the agent's own kick
of last cycle, which the agent knows, and bounces off the agent by the server's
collision rule if it ends overlapping it.  A ball an opponent can kick is believed
at rest (the framework's "opp has it": its next kick is unknown, so its free path
says nothing).  The agent's own state comes from sense_body every cycle.  Confidence
is 1 − age/confidence_cycles (age in cycles since last seen).  With full vision everything is seen
every cycle, so the beliefs are the exact state, but for that ball's velocity.
"""

import functools
import math

import numpy as np

from keepaway_mj import server
from keepaway_mj.kernels import kernel
from keepaway_mj.server import KICK
from keepaway_mj.skills.kicking import kick_gain
from keepaway_mj.skills.motion import drift


@kernel
def update(visible, obs_pos, obs_vel, obs_heading, age, kicked, keepers, fullstate, c, pos, vel,
           facing, conf):
  """Advances every agent's beliefs (agents, objects, ...) by one cycle, in place.

  Args:
    visible, obs_pos, obs_vel, obs_heading, age: the observation's arrays (other players'
      body directions are kept as last seen, with no prediction).
    kicked: (agents, 2) each agent's own kick acceleration of last cycle (m/cycle²).
    keepers: how many agents are keepers (they come first); the rest are takers.
    fullstate: the observations are the exact state every cycle (vision "full"), taken as
      they come, as the framework takes a fullstate message.
    c: `constants.make()`'s record.
  """
  agents, objects = age.shape
  for i in range(agents):
    for j in range(1, objects):
      if visible[i, j]:
        for k in range(2):
          pos[i, j, k], vel[i, j, k] = obs_pos[i, j, k], obs_vel[i, j, k]
        facing[i, j] = obs_heading[i, j]
      elif math.isinf(age[i, j]):
        for k in range(2):
          pos[i, j, k], vel[i, j, k] = 0.0, 0.0
      else:
        pos[i, j, 0], pos[i, j, 1], vel[i, j, 0], vel[i, j, 1] = drift(
            pos[i, j, 0], pos[i, j, 1], vel[i, j, 0], vel[i, j, 1], c.player_decay)
    for j in range(objects):
      conf[i, j] = max(0.0, 1.0 - age[i, j] / c.confidence_cycles)
    # The ball last: its collision test needs the agent's own position of this cycle.
    if math.isinf(age[i, 0]):
      pos[i, 0, :], vel[i, 0, :] = 0.0, 0.0
    else:
      _ball(visible[i, 0], obs_pos[i, 0], obs_vel[i, 0], kicked[i], i + 1, fullstate, c, pos[i],
            vel[i])
      first, last = (keepers + 1, objects) if i < keepers else (1, keepers + 1)
      own_kick = kicked[i, 0] != 0.0 or kicked[i, 1] != 0.0
      if not (own_kick and not visible[i, 0]):
        _opponent_has_it(visible[i, 0], i + 1, first, last, conf[i], c, pos[i], vel[i])


@kernel
def _opponent_has_it(seen, me, first, last, conf, c, pos, vel):
  """The framework's rule: the ball's velocity is believed zero while a known opponent
  (objects [first, last)) can kick it.

  On a see (WorldModelUpdate.cc `calculateStateBall`) any opponent within kickable range
  of the seen ball counts, unless the ball is kickable by the agent too; when dead-reckoned
  (`updateDynamicObjectForNextCycle`, not after the agent's own kick, which it predicts
  instead) the opponent nearest the ball does.  Without it a taker with exact vision chases
  the ball's free path, which the holder's next kick cancels, and turns every cycle.
  """
  bx, by = pos[0, 0], pos[0, 1]
  if seen and (pos[me, 0] - bx) ** 2 + (pos[me, 1] - by) ** 2 <= c.kickable_radius ** 2:
    return
  nearest, nearest_d = -1, math.inf
  for j in range(first, last):
    if conf[j] < c.known_confidence:
      continue
    d = (pos[j, 0] - bx) ** 2 + (pos[j, 1] - by) ** 2
    if d < nearest_d:
      nearest, nearest_d = j, d
  if nearest >= 0 and nearest_d < c.kickable_radius ** 2:
    vel[0, 0], vel[0, 1] = 0.0, 0.0


@kernel
def _ball(seen, seen_pos, seen_vel, kicked, me, fullstate, c, pos, vel):
  """One agent's ball belief: its prediction by the server's motion (its own kick, move,
  decay) and collision with the agent, and on a see the seen position and velocity.

  As the framework's see (`calculateStateBall`), a seen velocity within 2·ball_rand·|v| of
  the predicted v in both components is averaged with it, and a speed over
  (1 + ball_rand)·ball_speed_max set to the maximum; a fullstate is taken as it comes.
  """
  if seen and fullstate:
    pos[0, 0], pos[0, 1] = seen_pos[0], seen_pos[1]
    vel[0, 0], vel[0, 1] = seen_vel[0], seen_vel[1]
    return
  vx, vy = server.clip_norm(vel[0, 0] + kicked[0], vel[0, 1] + kicked[1], c.ball_speed_max)
  pos[0, 0], pos[0, 1], vel[0, 0], vel[0, 1] = drift(pos[0, 0], pos[0, 1], vx, vy, c.ball_decay)
  _own_collision(pos, vel, me, c)
  if not seen:
    return
  pos[0, 0], pos[0, 1] = seen_pos[0], seen_pos[1]
  tolerance = 2.0 * c.ball_rand * math.sqrt(vel[0, 0] ** 2 + vel[0, 1] ** 2)
  if abs(seen_vel[0] - vel[0, 0]) <= tolerance and abs(seen_vel[1] - vel[0, 1]) <= tolerance:
    vel[0, 0], vel[0, 1] = (seen_vel[0] + vel[0, 0]) / 2.0, (seen_vel[1] + vel[0, 1]) / 2.0
  else:
    vel[0, 0], vel[0, 1] = seen_vel[0], seen_vel[1]
  # A seen speed beyond what the noise allows is taken as the cap.
  speed = math.sqrt(vel[0, 0] ** 2 + vel[0, 1] ** 2)
  if speed > (1.0 + c.ball_rand) * c.ball_speed_max:
    scale = c.ball_speed_max / speed
    vel[0, 0], vel[0, 1] = vel[0, 0] * scale, vel[0, 1] * scale


@kernel
def _own_collision(pos, vel, me, c):
  """The server's collision rule on a dead-reckoned ball that ends overlapping the agent.

  The agent's own position is exact (sense_body), so, as the framework's sense_body
  collision test does, it can tell that the ball hit it: the ball is put touching
  it along the line of centres and its velocity multiplied by collision_bounce.  A pass that
  reaches the receiver between two sees stops there instead of flying on through it.
  (Other players' positions are only beliefs; the same rule applied to them
  measured worse.)
  """
  dx, dy = pos[0, 0] - pos[me, 0], pos[0, 1] - pos[me, 1]
  d = math.sqrt(dx * dx + dy * dy)
  if d >= c.touch or d == 0.0:
    return
  pos[0, 0], pos[0, 1] = pos[me, 0] + dx * c.touch / d, pos[me, 1] + dy * c.touch / d
  vel[0, 0] *= c.collision_bounce
  vel[0, 1] *= c.collision_bounce


@kernel
def own_kick(me, pos, heading, row, c, kicked_out):
  """Stores the ball acceleration agent object `me`'s command `row` gives, as it believes."""
  kicked_out[0], kicked_out[1] = 0.0, 0.0
  if row[0] != KICK:
    return
  dx, dy = pos[0, 0] - pos[me, 0], pos[0, 1] - pos[me, 1]
  if dx * dx + dy * dy > c.kickable_radius ** 2:
    return
  a = row[1] * kick_gain(me, pos, heading, c)
  angle = heading + row[2] * math.pi
  kicked_out[0], kicked_out[1] = a * math.cos(angle), a * math.sin(angle)


@functools.cache
def _beliefs_dtype(agents: int) -> np.dtype:
  """One dtype object per size: numba knows a record dtype by identity (`constants._dtype`)."""
  objects = agents + 1
  return np.dtype([("position", np.float64, (agents, objects, 2)),
                   ("velocity", np.float64, (agents, objects, 2)),
                   ("heading", np.float64, (agents, objects)),
                   ("confidence", np.float64, (agents, objects)),
                   ("kicked", np.float64, (agents, 2))])


class WorldModel:
  """Beliefs of every agent: position, velocity (agents, objects, 2) and confidence."""

  def __init__(self, agents: int):
    # One record, so that the team's kernel takes all four in one argument.
    self.record = np.zeros(1, _beliefs_dtype(agents))
    beliefs = self.record[0]
    self.position, self.velocity = beliefs["position"], beliefs["velocity"]
    self.confidence, self.kicked = beliefs["confidence"], beliefs["kicked"]
    self.heading = beliefs["heading"]

  def reset(self) -> None:
    """Forgets everything, for a new episode."""
    self.position[:] = 0.0
    self.velocity[:] = 0.0
    self.confidence[:] = 0.0
    self.heading[:] = 0.0
    self.kicked[:] = 0.0
