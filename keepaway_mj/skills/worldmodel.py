"""Each agent's beliefs, built only from its own observations and its own commands.

After the framework's world model, in its order (`WorldModel::updateAll`): a see that
reached the agent after last cycle's think (the state of last cycle) first; then this
cycle's sense_body, which dead-reckons the ball (the agent's own kick of last cycle, or its
free path) and the other players one cycle, and tells the agent's own velocity, by which it
moves itself (`_own_position`: a see places it anew); then a see of this cycle; then what a
teammate said of the ball last cycle (`communication.hear`).  A seen object is believed where
it was seen (a seen ball's velocity averaged with the belief when they agree).  A ball an
opponent can kick is believed at rest (the framework's "opp has it": its next kick is
unknown, so its free path says nothing).
The agent feels a collision with the ball in its own velocity, as sense_body reports it
(`_felt_collision`).  Confidence is 1 − age/confidence_cycles (age in cycles since last
seen).  With full vision everything is seen every cycle, so the beliefs are the exact
state, but for that ball's velocity.
"""
import functools
import math

import numpy as np

from keepaway_mj import server
from keepaway_mj.kernels import kernel
from keepaway_mj.server import DASH, KICK, TURN
from keepaway_mj.skills import communication
from keepaway_mj.skills.kicking import kick_gain
from keepaway_mj.skills.motion import drift


@kernel
def update(visible, obs_pos, obs_vel, obs_heading, age, kicked, heard, keepers, fullstate, c, pos,
           vel, facing, conf, felt):
  """Advances every agent's beliefs (agents, objects, ...) by one cycle, in place.

  Args:
    visible, obs_pos, obs_vel, obs_heading, age: the observation's arrays (other players'
      body directions are kept as last seen, with no prediction).
    kicked: (agents, 8) each agent's own command of last cycle, as `own_kick` stores it.
    heard: (agents, `communication.SAID`) what each heard a teammate say of the ball last
      cycle (`communication.say`), taken after the sees; not with fullstate.
    keepers: how many agents are keepers (they come first); the rest are takers.
    fullstate: the observations are the exact state every cycle (vision "full"), taken as
      they come, as the framework takes a fullstate message.
    c: `constants.make()`'s record.
    felt: (agents,) set to 1 where the agent's sense_body felt a collision this cycle
      (`_felt_collision`; never under fullstate), else 0.
  """
  agents, objects = age.shape
  for i in range(agents):
    me = i + 1
    keeper = i < keepers
    first, last = (keepers + 1, objects) if keeper else (1, keepers + 1)
    for j in range(objects):
      conf[i, j] = max(0.0, 1.0 - age[i, j] / c.confidence_cycles)
    felt[i] = 0.0
    if visible[i, 0] and fullstate:
      _take_all(visible, obs_pos, obs_vel, obs_heading, age, i, pos, vel, facing)
      _opponent_has_it(pos[i, me, 0], pos[i, me, 1], first, last, conf[i], c, pos[i], vel[i])
      continue
    # The framework's order (WorldModel::updateAll): a see that came after last cycle's
    # think (state of last cycle) first, then this cycle's sense_body (the ball, then the
    # players, each dead-reckoned one cycle), then a see of this cycle.
    late_ball = visible[i, 0] and age[i, 0] >= 1.0
    # Where the agent believed itself last cycle; a late see places it there anew.
    if visible[i, me] and age[i, me] >= 1.0:
      own_x, own_y = obs_pos[i, me, 0], obs_pos[i, me, 1]
    else:
      own_x, own_y = pos[i, me, 0], pos[i, me, 1]
    own_vx, own_vy = vel[i, me, 0], vel[i, me, 1]
    for j in range(1, objects):
      if j != me and visible[i, j] and age[i, j] >= 1.0:
        for k in range(2):
          pos[i, j, k], vel[i, j, k] = obs_pos[i, j, k], obs_vel[i, j, k]
        facing[i, j] = obs_heading[i, j]
    if math.isinf(age[i, 0]):
      pos[i, 0, :], vel[i, 0, :] = 0.0, 0.0
    else:
      if late_ball:
        _see_ball(obs_pos[i, 0], obs_vel[i, 0], own_x, own_y, first, last, conf[i], c, pos[i],
                  vel[i])
      _sense_ball(kicked[i], late_ball, own_x, own_y, first, last, conf[i], c, pos[i], vel[i])
    # sense_body: the agent's own velocity and body of this cycle, and its position
    # dead-reckoned (`_own_position`) until a see of this cycle places it.
    vel[i, me, 0], vel[i, me, 1] = obs_vel[i, me, 0], obs_vel[i, me, 1]
    facing[i, me] = obs_heading[i, me]
    if _own_position(own_x, own_y, own_vx, own_vy, kicked[i], me, not math.isinf(age[i, 0]),
                     conf[i], c, pos[i], vel[i]):
      felt[i] = 1.0
    if visible[i, me] and age[i, me] < 1.0:
      pos[i, me, 0], pos[i, me, 1] = obs_pos[i, me, 0], obs_pos[i, me, 1]
    bvx = vel[i, 0, 0] if keeper else -vel[i, 0, 0]
    fastest, fd = -1, math.inf
    for j in range(first, last):
      if not math.isinf(age[i, j]):
        dd = (pos[i, j, 0] - pos[i, 0, 0]) ** 2 + (pos[i, j, 1] - pos[i, 0, 1]) ** 2
        if dd < fd:
          fastest, fd = j, dd
    for j in range(1, objects):
      if j == me:
        continue
      if math.isinf(age[i, j]):
        for k in range(2):
          pos[i, j, k], vel[i, j, k] = 0.0, 0.0
        continue
      if first <= j < last:
        # The framework's dead reckoning of opponents (updateDynamicObjectForNextCycle): the
        # one nearest the ball steps 0.3 m toward it, the others 0.25 m (0.5 m past
        # 1 m/cycle) along x the way the ball goes; a soccer heuristic its players play by.
        if j == fastest:
          a = math.atan2(pos[i, 0, 1] - pos[i, j, 1], pos[i, 0, 0] - pos[i, j, 0])
          pos[i, j, 0] += 0.3 * math.cos(a)
          pos[i, j, 1] += 0.3 * math.sin(a)
        else:
          step = (0.5 if bvx > 1.0 else 0.25) if bvx > 0.0 else -(0.5 if bvx < -1.0 else 0.25)
          pos[i, j, 0] += step if keeper else -step
        vel[i, j, 0] *= c.player_decay
        vel[i, j, 1] *= c.player_decay
      else:
        pos[i, j, 0], pos[i, j, 1], vel[i, j, 0], vel[i, j, 1] = drift(
            pos[i, j, 0], pos[i, j, 1], vel[i, j, 0], vel[i, j, 1], c.player_decay)
    # A see of this cycle.
    for j in range(1, objects):
      if j != me and visible[i, j] and age[i, j] < 1.0:
        for k in range(2):
          pos[i, j, k], vel[i, j, k] = obs_pos[i, j, k], obs_vel[i, j, k]
        facing[i, j] = obs_heading[i, j]
    if visible[i, 0] and not late_ball:
      _see_ball(obs_pos[i, 0], obs_vel[i, 0], pos[i, me, 0], pos[i, me, 1], first, last, conf[i],
                c, pos[i], vel[i])
    # Then what a teammate said (`WorldModel::updateAll` hears last), believed as if seen
    # a cycle or more ago (`getTimeFromConfidence`).
    if communication.hear(heard[i], me, age[i, 0], c, pos[i], vel[i]):
      conf[i, 0] = max(conf[i, 0], 1.0 - (1.0 + heard[i, 5]) / c.confidence_cycles)


@kernel
def _take_all(visible, obs_pos, obs_vel, obs_heading, age, i, pos, vel, facing):
  """A fullstate message, taken as it comes."""
  for j in range(age.shape[1]):
    if visible[i, j]:
      for k in range(2):
        pos[i, j, k], vel[i, j, k] = obs_pos[i, j, k], obs_vel[i, j, k]
      facing[i, j] = obs_heading[i, j]
    elif math.isinf(age[i, j]):
      for k in range(2):
        pos[i, j, k], vel[i, j, k] = 0.0, 0.0


@kernel
def _see_ball(seen_pos, seen_vel, own_x, own_y, first, last, conf, c, pos, vel):
  """The framework's `calculateStateBall`: the seen position; the seen velocity, averaged with
  the belief's when within 2·ball_rand·|v| in both components; zero while a known opponent
  is within kickable range of it and the agent (at (own_x, own_y)) is not; a speed over
  (1 + ball_rand)·ball_speed_max set to the maximum."""
  pos[0, 0], pos[0, 1] = seen_pos[0], seen_pos[1]
  tolerance = 2.0 * c.ball_rand * math.sqrt(vel[0, 0] ** 2 + vel[0, 1] ** 2)
  if abs(seen_vel[0] - vel[0, 0]) <= tolerance and abs(seen_vel[1] - vel[0, 1]) <= tolerance:
    vel[0, 0], vel[0, 1] = (seen_vel[0] + vel[0, 0]) / 2.0, (seen_vel[1] + vel[0, 1]) / 2.0
  else:
    vel[0, 0], vel[0, 1] = seen_vel[0], seen_vel[1]
  if _opponent_has_it(own_x, own_y, first, last, conf, c, pos, vel):
    return
  speed = math.sqrt(vel[0, 0] ** 2 + vel[0, 1] ** 2)
  if speed > (1.0 + c.ball_rand) * c.ball_speed_max:
    scale = c.ball_speed_max / speed
    vel[0, 0], vel[0, 1] = vel[0, 0] * scale, vel[0, 1] * scale


@kernel
def _sense_ball(kicked, late, own_x, own_y, first, last, conf, c, pos, vel):
  """The framework's ball after sense_body (`updateAgentAndBallAfterSense`): the agent's own
  kick of last cycle, when the believed ball was kickable; otherwise its free path, and at
  rest if it ends within kickable range of the known opponent nearest where it was ("opp
  has it").  After a late see the kick is worked out again from the seen ball, as
  `predictBallInfoAfterCommand` does."""
  r2 = c.kickable_radius ** 2
  near = (own_x - pos[0, 0]) ** 2 + (own_y - pos[0, 1]) ** 2 <= r2
  if kicked[2] != 0.0 and near:
    ax, ay = kicked[0], kicked[1]
    if late:
      dx, dy = pos[0, 0] - own_x, pos[0, 1] - own_y
      d = math.sqrt(dx * dx + dy * dy)
      angle = server.wrap_angle(math.atan2(dy, dx) - kicked[4])
      a = kicked[2] * c.kick_accel_full * server.kick_effectiveness(
          d, angle, c.touch, c.kickable_margin, c.kick_dir_weight, c.kick_dist_weight)
      ax, ay = a * math.cos(kicked[3]), a * math.sin(kicked[3])
    vx, vy = server.clip_norm(vel[0, 0] + ax, vel[0, 1] + ay, c.ball_speed_max)
    pos[0, 0], pos[0, 1], vel[0, 0], vel[0, 1] = drift(pos[0, 0], pos[0, 1], vx, vy, c.ball_decay)
    return
  if kicked[2] == 0.0 and (kicked[0] != 0.0 or kicked[1] != 0.0):
    # A kick whose command is not known (the see replay hands the true acceleration).
    vx, vy = server.clip_norm(vel[0, 0] + kicked[0], vel[0, 1] + kicked[1], c.ball_speed_max)
    pos[0, 0], pos[0, 1], vel[0, 0], vel[0, 1] = drift(pos[0, 0], pos[0, 1], vx, vy, c.ball_decay)
    return
  nearest, nearest_d = -1, math.inf
  for j in range(first, last):
    if conf[j] >= c.known_confidence:
      d = (pos[j, 0] - pos[0, 0]) ** 2 + (pos[j, 1] - pos[0, 1]) ** 2
      if d < nearest_d:
        nearest, nearest_d = j, d
  pos[0, 0], pos[0, 1], vel[0, 0], vel[0, 1] = drift(pos[0, 0], pos[0, 1], vel[0, 0], vel[0, 1],
                                                     c.ball_decay)
  if nearest >= 0 and (pos[nearest, 0] - pos[0, 0]) ** 2 + (pos[nearest, 1] - pos[0, 1]) ** 2 < r2:
    vel[0, 0], vel[0, 1] = 0.0, 0.0


@kernel
def _opponent_has_it(own_x, own_y, first, last, conf, c, pos, vel):
  """The framework's "opp has it" on a see (`calculateStateBall`): the ball's velocity is
  believed zero, and True returned, while a known opponent (objects [first, last)) is within
  kickable range of it and the agent (at (own_x, own_y)) is not.  Without it a taker with
  exact vision chases the ball's free path, which the holder's next kick cancels, and turns
  every cycle."""
  r2 = c.kickable_radius ** 2
  if (own_x - pos[0, 0]) ** 2 + (own_y - pos[0, 1]) ** 2 <= r2:
    return False
  for j in range(first, last):
    if conf[j] >= c.known_confidence and (
        (pos[j, 0] - pos[0, 0]) ** 2 + (pos[j, 1] - pos[0, 1]) ** 2 < r2):
      vel[0, 0], vel[0, 1] = 0.0, 0.0
      return True
  return False


@kernel
def _own_position(own_x, own_y, own_vx, own_vy, kicked, me, ball_known, conf, c, pos, vel):
  """The agent's position after sense_body, as the framework dead-reckons it from last
  cycle's belief (`updateAgentAndBallAfterSense`): moved by the velocity sense_body reports
  (÷ player_decay: the move that left it so), exact but for a collision, which the server
  undoes and the report does not show; where the framework feels a collision
  (`_felt_collision`), moved as its last command predicted.  The true place comes back with
  the next see.  Returns whether it felt a collision."""
  hit, px, py = False, own_x, own_y
  if ball_known:
    hit, px, py = _felt_collision(own_x, own_y, own_vx, own_vy, kicked, me, conf, c, pos, vel)
  if hit:
    pos[me, 0], pos[me, 1] = px, py
  else:
    svx, svy = _sensed(vel[me, 0], vel[me, 1])
    pos[me, 0] = own_x + svx / c.player_decay
    pos[me, 1] = own_y + svy / c.player_decay
  return hit


@kernel
def _felt_collision(own_x, own_y, own_vx, own_vy, kicked, me, conf, c, pos, vel):
  """The framework's collision test after sense_body (`updateAgentAndBallAfterSense`): the
  agent's own velocity, as sense_body reports it, against what its last command predicted.
  Stopped, or turned back and cut below a quarter, with the ball near: the ball or a player
  hit it.  Returns (hit, x, y), (x, y) where its last command would have put it.  If the
  ball hit it, the ball is put 0.2 m from there with its velocity times −0.1
  (`updateBallForCollision`)."""
  # The framework knows its velocity only as sense_body reports it, the speed to 0.01.
  pvx, pvy = _sensed(own_vx, own_vy)
  px, py = own_x, own_y
  if kicked[7] != 0.0:     # a dash or a turn is predicted on; after a kick it stays as it was
    pvx, pvy = server.clip_norm(pvx + kicked[5], pvy + kicked[6], c.player_speed_max)
    px, py = own_x + pvx, own_y + pvy
    pvx, pvy = pvx * c.player_decay, pvy * c.player_decay
  nvx, nvy = _sensed(vel[me, 0], vel[me, 1])
  felt = math.sqrt(nvx * nvx + nvy * nvy)
  predicted = math.sqrt(pvx * pvx + pvy * pvy)
  dx, dy = pos[0, 0] - px, pos[0, 1] - py
  d = math.sqrt(dx * dx + dy * dy)
  hit = (felt < 1e-4 and predicted > 0.01 and d < 0.8) or (d < c.touch and felt < 1e-4) or (
      d < c.kickable_radius + 0.5 and felt > 1e-4
      and ((pvx > 0.0) != (nvx > 0.0) or abs(pvx) < 0.08)
      and ((pvy > 0.0) != (nvy > 0.0) or abs(pvy) < 0.08)
      and felt < 0.25 * predicted)
  if not hit:
    return False, px, py
  for j in range(1, pos.shape[0]):
    if j != me and conf[j] >= c.known_confidence and (
        (pos[j, 0] - own_x) ** 2 + (pos[j, 1] - own_y) ** 2 <= d * d):
      return True, px, py             # a player nearer than the ball: it hit the player
  if d == 0.0:
    return True, px, py
  pos[0, 0], pos[0, 1] = px + dx * 0.2 / d, py + dy * 0.2 / d
  vel[0, 0] *= -0.1
  vel[0, 1] *= -0.1
  return True, px, py


@kernel
def _sensed(vx, vy):
  """A velocity as sense_body reports it: the speed rounded to 0.01 (`Quantize`)."""
  speed = math.sqrt(vx * vx + vy * vy)
  if speed == 0.0:
    return 0.0, 0.0
  scale = np.rint(speed * 100.0) / 100.0 / speed
  return vx * scale, vy * scale


@kernel
def own_kick(me, pos, heading, row, c, kicked_out):
  """Stores what agent object `me`'s command `row` does, as it believes, for next cycle's
  sense_body: [0:2] the kick's ball acceleration (zero if the ball is out of reach), [2:5]
  its power, absolute direction and the body direction it was sent with (a late see's
  ball works it out again), [5:7] a dash's acceleration, [7] 1 after a dash or a turn
  (the framework predicts its own velocity on; after a kick it keeps last cycle's)."""
  kicked_out[:] = 0.0
  if row[0] == DASH or row[0] == TURN:
    kicked_out[7] = 1.0
  if row[0] == DASH:
    a = row[1] * c.dash_accel_full
    kicked_out[5] = a * math.cos(heading)
    kicked_out[6] = a * math.sin(heading)
  if row[0] != KICK:
    return
  dx, dy = pos[0, 0] - pos[me, 0], pos[0, 1] - pos[me, 1]
  if dx * dx + dy * dy > c.kickable_radius ** 2:
    return
  a = row[1] * kick_gain(me, pos, heading, c)
  angle = heading + row[2] * math.pi
  kicked_out[0], kicked_out[1] = a * math.cos(angle), a * math.sin(angle)
  kicked_out[2], kicked_out[3], kicked_out[4] = row[1], angle, heading


@functools.cache
def _beliefs_dtype(agents: int) -> np.dtype:
  """One dtype object per size: numba knows a record dtype by identity (`constants._dtype`)."""
  objects = agents + 1
  return np.dtype([("position", np.float64, (agents, objects, 2)),
                   ("velocity", np.float64, (agents, objects, 2)),
                   ("heading", np.float64, (agents, objects)),
                   ("confidence", np.float64, (agents, objects)),
                   ("kicked", np.float64, (agents, 8)),
                   ("felt", np.float64, (agents,))])


class WorldModel:
  """Beliefs of every agent: position, velocity (agents, objects, 2) and confidence, each
  agent's last command (`own_kick`) and whether it felt a collision this cycle."""

  def __init__(self, agents: int):
    # One record, so that the team's kernel takes all four in one argument.
    self.record = np.zeros(1, _beliefs_dtype(agents))
    beliefs = self.record[0]
    self.position, self.velocity = beliefs["position"], beliefs["velocity"]
    self.confidence, self.kicked = beliefs["confidence"], beliefs["kicked"]
    self.heading, self.felt = beliefs["heading"], beliefs["felt"]

  def reset(self) -> None:
    """A new episode: forgets the ball and the other players, as the referee's message makes
    the framework's players do (`WorldModel::resetEpisode`), but not where each agent
    believes itself, its velocity or its last command, which the framework keeps until its
    next see and sense_body put them right."""
    agents = self.position.shape[0]
    own = [(self.position[i, i + 1].copy(), self.velocity[i, i + 1].copy())
           for i in range(agents)]
    kicked = self.kicked.copy()
    self.forget()
    for i, (p, v) in enumerate(own):
      self.position[i, i + 1], self.velocity[i, i + 1] = p, v
    self.kicked[:] = kicked

  def forget(self) -> None:
    """Forgets everything, as a newly started player knows nothing."""
    self.position[:] = 0.0
    self.velocity[:] = 0.0
    self.confidence[:] = 0.0
    self.heading[:] = 0.0
    self.kicked[:] = 0.0
    self.felt[:] = 0.0
