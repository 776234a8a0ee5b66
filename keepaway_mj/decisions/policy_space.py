"""The policy space of Figure 2, applied to every forward every cycle, beside the takers' strategy.

For a forward:
  a teammate has the ball or can reach it sooner  -> GetOpen
  else, the ball is not kickable                  -> GoToBall
  else it is a decision step: the decision policy picks Hold (0) or Pass(k), k counted
  from the nearest teammate.
A pass that takes several kicks carries on without new decisions, to the k-th nearest
teammate as ranked again each cycle (the framework's follow-through).  Each forward
judges all of this from its own world model.  Every player sends one command row
[command, power, direction, neck] a cycle, as the task takes it.
"""

import functools
import math
from typing import NamedTuple

import numpy as np

from keepaway_mj import constants
from keepaway_mj.decisions.state_variables import count as state_variables_count
from keepaway_mj.decisions.state_variables import by_distance, state_variables
from keepaway_mj.kernels import kernel
from keepaway_mj.skills import DECIDE, FIND_BALL, GETOPEN, GOTOBALL, HOLD, PASS
from keepaway_mj.skills import communication, fastest, worldmodel
from keepaway_mj.skills.getopen import get_open_command
from keepaway_mj.server import KICK, NONE
from keepaway_mj.skills.gotoball import KEEPERS_FORWARD, go_to_ball, nearest_known_distance
from keepaway_mj.skills.holdball import hold_ball
from keepaway_mj.skills.interception import intercept
from keepaway_mj.skills.look import align_neck, neck_toward, scan_neck, search_ball
from keepaway_mj.skills.motion import ball_after
from keepaway_mj.skills.passball import pass_ball
from keepaway_mj.skills import taker
from keepaway_mj.skills.taker import nearest


@kernel
def forward_command(me, pos, vel, facing, conf, heading, neck, keepers, pass_rank, chase,
                    fullstate, c, out):
  """Figure 2 for one forward, keeper object `me`: fills `out`; returns its skill.

  `pass_rank` holds the k of a Pass(k) under way, or −1; it is cleared once the ball is
  out of the passer's reach.  Each of its kicks goes to the k-th nearest teammate now, as
  `KeepawayPlayer::keeperWithBall` follows a pass through by its action number: when two
  teammates swap ranks mid-pass, the framework's kicks (and so ours) change target.  A
  teammate's interception is judged from its body direction as last seen (`facing`), or as
  if it faced the ball if never seen.
  `chase` is this forward's interception memory (`interception.intercept_ball`).
  `fullstate` (full vision): as the framework's keeper under fullstate, a kickable ball is
  a decision step whoever else has it too, and who gets to the ball first and where a
  pass will come from are the framework's (`skills.fastest`).
  """
  i = me - 1
  mx, my, mvx, mvy = pos[me, 0], pos[me, 1], vel[me, 0], vel[me, 1]
  speed = math.sqrt(mvx * mvx + mvy * mvy)
  if conf[0] < c.lost_confidence:
    pass_rank[i] = -1
    search_ball(heading, speed, c, out)
    align_neck(neck, c, out)
    return FIND_BALL
  bx, by = pos[0, 0], pos[0, 1]
  ball_angle = math.atan2(by - my, bx - mx)
  r2 = c.kickable_radius ** 2
  my_d = (mx - bx) ** 2 + (my - by) ** 2
  if pass_rank[i] > 0:
    if my_d <= r2:
      to = by_distance(pos, me, 1, keepers + 1)[pass_rank[i] - 1]
      pressed = _opponent_within(pos, bx, by, keepers + 1, c.pass_pressed_range)
      pass_ball(me, pos, vel, heading, to, pressed, c, out)
      scan_neck(me, pos, conf, heading, neck, speed, c, out)
      return PASS
    pass_rank[i] = -1
  if fullstate:
    return _fullstate_forward(me, pos, vel, conf, heading, neck, keepers, chase, my_d <= r2,
                              ball_angle, speed, c, out)
  mate_has = False
  for j in range(1, keepers + 1):
    d = (pos[j, 0] - bx) ** 2 + (pos[j, 1] - by) ** 2
    if j != me and d <= r2 and (d < my_d or (d == my_d and j < me)):
      mate_has = True
  if my_d <= r2 and not mate_has:
    out[0], out[1], out[2] = NONE, 0.0, 0.0
    scan_neck(me, pos, conf, heading, neck, speed, c, out)
    return DECIDE
  if mate_has:
    # A teammate has the ball: get open for a pass from it.  No interception matters.
    return _get_open(me, pos, vel, heading, neck, speed, bx, by, keepers, c, out)
  my_t, my_x, my_y = intercept(me, pos, vel, heading, c)
  lead_t, lead_x, lead_y = math.inf, bx, by
  for j in range(1, keepers + 1):
    if j == me:
      continue
    # Only whether a teammate beats me matters, so its search stops at my time.
    body = facing[j]
    if math.isnan(body):
      body = math.atan2(by - pos[j, 1], bx - pos[j, 0])
    t, x, y = intercept(j, pos, vel, body, c, my_t)
    if (t < my_t or (t == my_t and j < me)) and t < lead_t:
      lead_t, lead_x, lead_y = t, x, y
  if lead_t < math.inf:
    # A teammate gets there sooner: get open for a pass from where it will take the ball.
    return _get_open(me, pos, vel, heading, neck, speed, lead_x, lead_y, keepers, c, out)
  # GoToBall, toward the framework's own choice of interception point.
  opp_distance = nearest_known_distance(pos, conf, mx, my, keepers + 1, pos.shape[0], c)
  go_to_ball(me, pos, vel, heading, KEEPERS_FORWARD, opp_distance, chase, c, out)
  neck_toward(heading, neck, speed, ball_angle, c, out)
  return GOTOBALL


@kernel
def _fullstate_forward(me, pos, vel, conf, heading, neck, keepers, chase, kickable, ball_angle,
                       speed, c, out):
  """`forward_command` after the pass under way, under fullstate: `KeepawayPlayer::keeper`.
  A kickable ball is a decision step; else the agent intercepts if it is the fastest
  teammate (`fastest.fastest_teammate`), and otherwise gets open for a pass from
  `fastest.pass_origin` of the fastest."""
  if kickable:
    out[0], out[1], out[2] = NONE, 0.0, 0.0
    scan_neck(me, pos, conf, heading, neck, speed, c, out)
    return DECIDE
  who, _ = fastest.fastest_teammate(me, pos, vel, heading, conf, keepers, c)
  if who == me:
    opp_distance = nearest_known_distance(pos, conf, pos[me, 0], pos[me, 1], keepers + 1,
                                          pos.shape[0], c)
    go_to_ball(me, pos, vel, heading, KEEPERS_FORWARD, opp_distance, chase, c, out)
    neck_toward(heading, neck, speed, ball_angle, c, out)
    return GOTOBALL
  if who > 0:
    ox, oy = fastest.pass_origin(who, me, pos, vel, heading, c)
  else:      # nobody: predictNrCyclesToObject(OBJECT_ILLEGAL, BALL) is 101
    ox, oy = ball_after(pos[0, 0], pos[0, 1], vel[0, 0], vel[0, 1], fastest.TOO_FAR, c)
  return _get_open(me, pos, vel, heading, neck, speed, ox, oy, keepers, c, out)


@kernel
def _get_open(me, pos, vel, heading, neck, speed, origin_x, origin_y, keepers, c, out):
  """GetOpen for a pass expected from (origin_x, origin_y), looking toward the centre."""
  get_open_command(me, pos, vel, heading, origin_x, origin_y, keepers + 1, c, out)
  neck_toward(heading, neck, speed, math.atan2(-pos[me, 1], -pos[me, 0]), c, out)
  return GETOPEN


@kernel
def _opponent_within(pos, x, y, first, distance):
  """Whether an opponent (objects first..) lies strictly within `distance` of (x, y): kickTo's
  test of the opponent nearest the ball."""
  for j in range(first, pos.shape[0]):
    if (pos[j, 0] - x) ** 2 + (pos[j, 1] - y) ** 2 < distance * distance:
      return True
  return False


@kernel
def say_all(keepers, m, w, c):
  """Fills `m.said`: what each player says of the ball with its last command (nothing after
  a silent cycle), from its beliefs then."""
  for i in range(m.said.shape[0]):
    communication.say(i + 1, w.position[i], w.velocity[i], w.confidence[i], m.rows[i],
                      w.kicked[i], m.hole[i] == 0, 1.0 if i < keepers else -1.0, c, m.said[i])


@kernel
def team_cycle(visible, obs_pos, obs_vel, obs_heading, age, kicks, heading, neck, keepers,
               takers_strategy, m, w, c):
  """Every player's beliefs, command and skill for one cycle, each from its own observation.

  `m` is the team's record (`_memory_dtype`), `w` the world model's (`worldmodel.WorldModel`),
  `kicks` each player's sense_body kick count (the observation's `self_kicks`).
  The takers play strategy number `takers_strategy` of `taker.TAKERS`.  For each forward at a
  decision step it also fills its state variables and its teammates from nearest to
  farthest.  Every command goes into the action arrays (`send_row`); a decision replaces its
  forward's.  Returns how many forwards must decide.  One kernel for the whole team, since
  each numba call costs about a microsecond.
  """
  chase = m.chase
  players = chase.shape[0]
  # What each player said last cycle; each hears one teammate of its side this cycle, in
  # turn.  In an episode's first cycle they hear what was said in the last cycle of the
  # episode before (`Team.reset`): the referee's message comes first, then those words.
  # Under fullstate nobody listens (`worldmodel.update` takes the fullstate message alone),
  # so nothing is said.
  heard = np.zeros((players, communication.SAID))
  if m.fullstate[0] == 0:
    if m.clock[0] > 0:
      say_all(keepers, m, w, c)
    for i in range(players):
      first, last = (0, keepers) if i < keepers else (keepers, players)
      if last - first > 1:
        k = (m.clock[0] + i) % (last - first - 1)
        j = first + k if first + k < i else first + k + 1
        heard[i] = m.said[j]
  m.clock[0] += 1
  for i in range(players):
    chase[i, 2] += 1.0          # cycles since each player's last interception search
    # sense_body's kick count: a kick sent last cycle that the server did not carry out (the
    # ball was out of reach) is not predicted.
    performed = kicks[i] > m.kicks_seen[i]
    m.kicks_seen[i] = kicks[i]
    m.hole[i] = 1 if m.command[i] == KICK and not performed else 0
    if m.hole[i]:
      w.kicked[i, :] = 0.0
  worldmodel.update(visible, obs_pos, obs_vel, obs_heading, age, w.kicked, heard, keepers,
                    m.fullstate[0] != 0, c, w.position, w.velocity, w.heading, w.confidence,
                    w.felt)
  for i in range(players):
    # After such a kick the framework's ActHandler sends nothing this cycle ("previous
    # message not processed yet") only where sense_body felt a collision: otherwise its
    # update marks every queued command processed (`updateAgentAndBallAfterSense`).  In the
    # server's logs 8 of 52 kicks not carried out were followed by a silent cycle.
    if m.hole[i] and w.felt[i] == 0.0:
      m.hole[i] = 0
  deciding = 0
  for i in range(heading.shape[0]):
    me = i + 1
    pos, vel, rows = w.position[i], w.velocity[i], m.rows
    rows[i, :] = 0.0
    if i < keepers:
      m.modes[i] = forward_command(me, pos, vel, w.heading[i], w.confidence[i], heading[i],
                                   neck[i], keepers, m.pass_rank, chase[i], m.fullstate[0] != 0, c,
                                   rows[i])
      if m.modes[i] == DECIDE:
        m.states[i], m.teammates[i] = state_variables(pos, me, keepers)
        deciding += 1
    else:
      m.modes[i] = taker.play(takers_strategy, me, pos, vel, w.heading[i], w.confidence[i],
                              heading[i], neck[i], keepers, chase[i], c, rows[i])
    send_row(i, heading, m, w, c)
  return deciding


@kernel
def _plan(visible, obs_pos, obs_vel, obs_heading, age, kicks, heading, neck, keepers,
          takers_strategy, memory, world, bundle):
  """`team_cycle` on the team's and the world model's records (one-element arrays)."""
  return team_cycle(visible, obs_pos, obs_vel, obs_heading, age, kicks, heading, neck, keepers,
                    takers_strategy, memory[0], world[0], bundle[0])


@kernel
def _last_words(keepers, memory, world, bundle):
  """`say_all` on the team's and the world model's records (one-element arrays)."""
  say_all(keepers, memory[0], world[0], bundle[0])


@kernel
def _carry_out(i, action, heading, neck, keepers, memory, world, bundle):
  """`possession_command` on the team's and the world model's records (one-element arrays)."""
  return possession_command(i, action, heading, neck, keepers, memory[0], world[0], bundle[0])


@kernel
def possession_command(i, action, heading, neck, keepers, m, w, c):
  """Carries out forward i's decision, Hold (0) or Pass(k) to m.teammates[i, k − 1], into its
  command row and the action arrays; returns the skill."""
  me, pos, vel, out = i + 1, w.position[i], w.velocity[i], m.rows[i]
  bx, by = pos[0, 0], pos[0, 1]
  mx, my, mvx, mvy = pos[me, 0], pos[me, 1], vel[me, 0], vel[me, 1]
  speed = math.sqrt(mvx * mvx + mvy * mvy)
  if action == 0:
    # The framework's holdBall shields from the opponent nearest the ball.
    opp = nearest(pos, bx, by, keepers + 1, pos.shape[0], -1)
    hold_ball(me, pos, vel, heading[i], opp, w.heading[i, opp], c.hold_distance, c.hold_ratio,
              c.pitch_half_length, c, out)
    skill = HOLD
  else:
    to = m.teammates[i, action - 1]
    m.pass_rank[i] = action
    pressed = _opponent_within(pos, bx, by, keepers + 1, c.pass_pressed_range)
    pass_ball(me, pos, vel, heading[i], to, pressed, c, out)
    skill = PASS
  scan_neck(me, pos, w.confidence[i], heading[i], neck[i], speed, c, out)
  send_row(i, heading, m, w, c)
  return skill


@kernel
def as_sent(value, scale):
  """A command value as the framework's players send it: ×`scale` (100 for a power, 180 for
  an angle in degrees) written as a C int (`%d`), so truncated toward zero."""
  # The tiny nudge keeps a value that is a whole number in degrees from falling to the next
  # one below by rounding in our radians-to-units arithmetic.
  nudge = 1e-9 if value >= 0.0 else -1e-9
  return float(int(value * scale + nudge)) / scale


@kernel
def send_row(i, heading, m, w, c):
  """Copies player i's command row into the action arrays, as the framework sends it
  (`as_sent`), and remembers its own kick as it believes it: unrounded, as the framework's
  world model predicts from the command before it is written out."""
  row = m.rows[i]
  if m.hole[i]:
    row[:] = 0.0                # decided, but not sent (see `team_cycle`)
  worldmodel.own_kick(i + 1, w.position[i], heading[i], row, c, w.kicked[i])
  m.command[i] = int(row[0])
  m.power[i] = as_sent(row[1], 100.0)
  m.direction[i] = as_sent(row[2], 180.0)
  m.neck[i] = as_sent(row[3], 180.0)


@functools.cache
def _memory_dtype(keepers: int, takers: int) -> np.dtype:
  """The team's record; one dtype object per size, as numba knows a record dtype by identity
  (see `constants._dtype`)."""
  players = keepers + takers
  return np.dtype([
      ("modes", np.int64, (players,)), ("rows", np.float64, (players, 4)),
      ("pass_rank", np.int64, (keepers,)),
      ("states", np.float64, (keepers, state_variables_count(keepers, takers))),
      ("teammates", np.int64, (keepers, keepers - 1)),
      ("chase", np.float64, (players, 3)),
      ("fullstate", np.int64, (1,)),
      ("command", np.int64, (players,)), ("power", np.float64, (players,)),
      ("direction", np.float64, (players,)), ("neck", np.float64, (players,)),
      ("kicks_seen", np.float64, (players,)), ("hole", np.int64, (players,)),
      ("said", np.float64, (players, communication.SAID)), ("clock", np.int64, (1,))])


class Decision(NamedTuple):
  """One decision step: which forward, its state variables, the action, the cycle."""

  forward: int
  state: np.ndarray
  action: int
  cycle: int


class Team:
  """Both sides: the forwards (keepers) in the policy space of Figure 2 with a decision
  policy, and the defenders (takers) played by a registered strategy.

  Args:
    keepers, takers, region: the task's sizes.
    policy: a `DecisionPolicy`, asked at every decision step (None: the caller decides,
      as the gymnasium adapter does).
    takers_strategy: a name in `keepaway_mj.skills.taker.TAKERS`.
    fullstate: the players see everything every cycle (vision "full"): the keepers then
      judge who gets to the ball first as the framework's do under fullstate
      (`skills.fastest`).
  """

  def __init__(self, keepers: int, takers: int, region: float, policy,
               takers_strategy: str = taker.DEFAULT, fullstate: bool = False):
    self.keepers, self.takers, self.region, self.policy = keepers, takers, region, policy
    self.takers_strategy = takers_strategy
    self.fullstate = bool(fullstate)
    self._takers = taker.number(takers_strategy)
    players = keepers + takers
    self.c = constants.make(region)
    self.world = worldmodel.WorldModel(players)
    # The team's arrays, as one record: the kernels take it in one argument.
    self.memory = np.zeros(1, _memory_dtype(keepers, takers))
    m = self.memory[0]
    self.modes, self.rows, self.pass_rank = m["modes"], m["rows"], m["pass_rank"]
    self.states, self.teammates = m["states"], m["teammates"]
    self.pass_rank[:] = -1
    m["fullstate"][0] = int(self.fullstate)
    self.chase = m["chase"]
    self._forget_chases()
    self.action = {"command": m["command"], "power": m["power"], "direction": m["direction"],
                   "neck": m["neck"]}

  def __getstate__(self):
    # Its arrays are views into two records, which a copy (pickle, deepcopy) would part
    # from them; the copy rebuilds them on its own records, in the shared dtypes.
    state = dict(args=(self.keepers, self.takers, self.region, self.policy,
                       self.takers_strategy, self.fullstate), memory=self.memory,
                 world=self.world.record)
    if hasattr(self, "_heading"):
      state.update(heading=self._heading, neck=self._neck)
    return state

  def __setstate__(self, state) -> None:
    self.__init__(*state["args"])
    self.memory[...] = state["memory"]
    self.world.record[...] = state["world"]
    if "heading" in state:
      self._heading, self._neck = state["heading"], state["neck"]

  def reset(self) -> None:
    """A new episode: forgets any pass under way and the beliefs the referee's message
    wipes (`worldmodel.WorldModel.reset`).  What each player said in the last cycle of the
    episode before is heard in the first of this one."""
    m = self.memory[0]
    if m["clock"][0] > 0 and not self.fullstate:
      _last_words(self.keepers, self.memory, self.world.record, self.c)
    else:
      m["said"] = 0.0
    self._new_episode()
    self.world.reset()

  def forget(self) -> None:
    """Forgets everything, as newly started players know nothing (a fresh task's first
    episode then plays as a fresh team's)."""
    self.memory[0]["said"] = 0.0
    self._new_episode()
    self.world.forget()

  def state(self) -> dict:
    """What carries over to the next episode, for a checkpoint: the team's and the world
    model's records, as bytes (copies)."""
    return {"team_memory": self.memory.view(np.uint8).copy(),
            "team_world": self.world.record.view(np.uint8).copy()}

  def load_state(self, state: dict) -> None:
    """Restores what `state` returned; ValueError if it is not this team's."""
    for key, record in (("team_memory", self.memory), ("team_world", self.world.record)):
      a = np.asarray(state[key])
      if a.dtype != np.uint8 or a.shape != (record.nbytes,):
        raise ValueError(f"{key} holds {a.size} {a.dtype} values; this team's is "
                         f"{record.nbytes} bytes")
    self.memory.view(np.uint8)[:] = state["team_memory"]
    self.world.record.view(np.uint8)[:] = state["team_world"]

  def _new_episode(self) -> None:
    self.pass_rank[:] = -1
    m = self.memory[0]
    m["kicks_seen"], m["hole"], m["command"], m["clock"] = 0.0, 0, 0, 0
    self._forget_chases()

  def _forget_chases(self) -> None:
    self.chase[:, :2] = np.nan
    self.chase[:, 2] = np.inf

  def plan(self, observation) -> list[int]:
    """Every player's command for this cycle; returns the forwards at a decision step.

    Their state variables are in `states[i]`; each needs `carry_out(i, action)`, and
    then `send()` gives the action for `env.step`.
    """
    self._heading, self._neck = observation["self_heading"], observation["self_neck"]
    deciding = _plan(observation["visible"], observation["position"], observation["velocity"],
                     observation["heading"], observation["age"], observation["self_kicks"],
                     self._heading, self._neck, self.keepers, self._takers,
                     self.memory, self.world.record, self.c)
    if not deciding:
      return []
    return [i for i in range(self.keepers) if self.modes[i] == DECIDE]

  def forward_has_ball(self) -> bool:
    """Whether, by the plan of this cycle, any forward has the ball within kicking range."""
    modes = self.modes[:self.keepers]
    return bool(((modes == DECIDE) | (modes == PASS)).any())

  def carry_out(self, i: int, action) -> None:
    """Turns forward i's decision, 0 (Hold) or k (pass to the k-th nearest), into its command."""
    if isinstance(action, (bool, np.bool_)) or not isinstance(action, (int, np.integer)) or not (
        0 <= action < self.keepers):
      raise ValueError(f"a decision must be an integer action 0 (hold) .. {self.keepers - 1} "
                       f"(pass to the k-th nearest teammate), got {action!r}")
    self.modes[i] = _carry_out(i, int(action), self._heading, self._neck, self.keepers,
                               self.memory, self.world.record, self.c)

  def send(self) -> dict:
    """This cycle's action for `env.step`, once every decision is carried out."""
    return self.action
