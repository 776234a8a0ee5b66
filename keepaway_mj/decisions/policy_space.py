"""The policy space of Figure 2, applied to every forward every cycle, and the takers' play.

For a forward:
  a teammate has the ball or can reach it sooner  -> GetOpen
  else, the ball is not kickable                  -> GoToBall
  else it is a decision step: the decision policy picks Hold (0) or Pass(k), k counted
  from the nearest teammate.
A pass that takes several kicks carries on without new decisions.  Each forward
judges all of this from its own world model.
"""

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from keepaway_mj.decisions.state_variables import count as state_variables_count
from keepaway_mj.decisions.state_variables import state_variables
from keepaway_mj.skills import DECIDE, FIND_BALL, GETOPEN, GOTOBALL, HOLD, PASS, constants
from keepaway_mj.skills.getopen import get_open
from keepaway_mj.skills.gotoball import intercept
from keepaway_mj.skills.holdball import hold_ball
from keepaway_mj.skills.kicking import dash_to_stop, dash_toward, kick_gain, turn_to
from keepaway_mj.skills.look import look_angle
from keepaway_mj.skills.passball import pass_ball
from keepaway_mj.skills.taker import nearest, taker_command
from keepaway_mj.skills.worldmodel import WorldModel, believe


@njit(cache=True)
def keeper_command(me, pos, vel, ball_conf, heading, keepers, passing_to, c, out):
  """Fills `out` with keeper object `me`'s [dash, kick] from its beliefs; returns its skill.

  `passing_to` holds the target object of a pass under way, or −1; it is cleared
  once the ball is out of the passer's reach.  A keeper that has lost the ball (only
  possible with limited vision) stops and looks for it before anything else.
  """
  i = me - 1
  if ball_conf < c.lost_confidence:
    passing_to[i] = -1
    out[0], out[1] = dash_to_stop(vel[me, 0], vel[me, 1], c)
    return FIND_BALL
  bx, by, bvx, bvy = pos[0, 0], pos[0, 1], vel[0, 0], vel[0, 1]
  mx, my, mvx, mvy = pos[me, 0], pos[me, 1], vel[me, 0], vel[me, 1]
  r2 = c.kickable_radius ** 2
  my_d = (mx - bx) ** 2 + (my - by) ** 2
  if passing_to[i] > 0:
    if my_d <= r2:
      to = passing_to[i]
      out[0], out[1] = dash_to_stop(mvx, mvy, c)
      out[2], out[3], _ = pass_ball(mx, my, heading, bx, by, bvx, bvy, pos[to, 0], pos[to, 1], c)
      return PASS
    passing_to[i] = -1
  my_t, my_x, my_y = intercept(mx, my, mvx, mvy, bx, by, bvx, bvy, c)
  mate_has, sooner = False, False
  lead_t, lead_x, lead_y = math.inf, bx, by
  for j in range(1, keepers + 1):
    if j == me:
      continue
    d = (pos[j, 0] - bx) ** 2 + (pos[j, 1] - by) ** 2
    if d <= r2 and (d < my_d or (d == my_d and j < me)):
      mate_has = True
    # Only whether a teammate beats me matters, so its search stops at my time.
    t, x, y = intercept(pos[j, 0], pos[j, 1], vel[j, 0], vel[j, 1], bx, by, bvx, bvy, c, my_t)
    if t < my_t or (t == my_t and j < me):
      sooner = True
      if t < lead_t:
        lead_t, lead_x, lead_y = t, x, y
  if my_d <= r2 and not mate_has:
    out[0], out[1] = dash_to_stop(mvx, mvy, c)
    return DECIDE
  if mate_has or sooner:
    # The expected pass origin: the ball, or where the fastest teammate will take it.
    ox, oy = (bx, by) if mate_has else (lead_x, lead_y)
    x, y = get_open(me, pos, ox, oy, keepers + 1, c)
    out[0], out[1] = dash_toward(mx, my, mvx, mvy, x, y, c)
    return GETOPEN
  out[0], out[1] = dash_toward(mx, my, mvx, mvy, my_x, my_y, c)
  return GOTOBALL


@njit(cache=True)
def own_kick(i, pos, heading, commands, c, kick_dv):
  """Remembers the ball velocity agent i's kick this cycle should add, for its world model."""
  kx, ky = commands[i, 2], commands[i, 3]
  if kx == 0.0 and ky == 0.0:
    kick_dv[i, 0], kick_dv[i, 1] = 0.0, 0.0
    return
  gain = kick_gain(pos[i + 1, 0], pos[i + 1, 1], heading, pos[0, 0], pos[0, 1], c)
  kick_dv[i, 0], kick_dv[i, 1] = kx * gain, ky * gain


@njit(cache=True)
def team_cycle(obs_pos, obs_vel, age, self_vel, heading, keepers, passing_to, c,
               belief_pos, belief_vel, confidence, kick_dv, modes, commands, states, teammates):
  """Every player's beliefs, command and skill for one cycle, each from its own observation.

  For each forward at a decision step it also fills its state variables and its
  teammates from nearest to farthest.  Returns how many forwards must decide.  One
  kernel for the whole team, since each numba call costs about a microsecond.
  """
  believe(obs_pos, obs_vel, age, 1, c, belief_pos, belief_vel, confidence)
  deciding = 0
  for i in range(heading.shape[0]):
    me = i + 1
    pos, vel = belief_pos[i], belief_vel[i]
    # A player knows its own last kick: if no see has shown the ball since, add it in.
    if age[i, 0] == 1.0:
      for k in range(2):
        vel[0, k] += kick_dv[i, k] * c.ball_decay
        pos[0, k] += kick_dv[i, k] * c.ball_step
    commands[i, :] = 0.0
    if i < keepers:
      modes[i] = keeper_command(me, pos, vel, confidence[i, 0], heading[i], keepers, passing_to,
                                c, commands[i])
      if modes[i] == DECIDE:
        states[i], teammates[i] = state_variables(pos, me, keepers)
        deciding += 1
    else:
      modes[i] = taker_command(me, pos, vel, confidence[i, 0], heading[i], keepers, c,
                               commands[i])
    own_kick(i, pos, heading[i], commands, c, kick_dv)
    speed = math.sqrt(self_vel[i, 0] ** 2 + self_vel[i, 1] ** 2)
    commands[i, 4] = turn_to(heading[i], look_angle(me, pos, confidence[i], heading[i], c),
                             speed, c)
  return deciding


@njit(cache=True)
def possession_command(me, action, teammates, pos, vel, heading, keepers, passing_to, c, commands,
                       kick_dv):
  """Carries out a decision: Hold (0) or Pass(k) to teammates[k − 1]; returns the skill."""
  mode = _possession(me, action, teammates, pos, vel, heading, keepers, passing_to, c,
                     commands[me - 1])
  own_kick(me - 1, pos, heading, commands, c, kick_dv)
  return mode


@njit(cache=True)
def _possession(me, action, teammates, pos, vel, heading, keepers, passing_to, c, out):
  bx, by, bvx, bvy = pos[0, 0], pos[0, 1], vel[0, 0], vel[0, 1]
  mx, my = pos[me, 0], pos[me, 1]
  if action == 0:
    opp = nearest(pos, mx, my, keepers + 1, pos.shape[0])
    out[2], out[3] = hold_ball(mx, my, vel[me, 0], vel[me, 1], heading, bx, by, bvx, bvy,
                               pos[opp, 0], pos[opp, 1], c)
    return HOLD
  to = teammates[action - 1]
  passing_to[me - 1] = to
  out[2], out[3], _ = pass_ball(mx, my, heading, bx, by, bvx, bvy, pos[to, 0], pos[to, 1], c)
  return PASS


class Decision(NamedTuple):
  """One decision step: which forward, its state variables, the action, the cycle."""

  forward: int
  state: np.ndarray
  action: int
  cycle: int


class Team:
  """All players: keepers in the Figure-2 policy space with a decision policy, and the takers.

  Args:
    keepers, takers, region: the task's sizes.
    policy: a `DecisionPolicy`, asked at every decision step.
  """

  def __init__(self, keepers: int, takers: int, region: float, policy):
    self.keepers, self.takers, self.policy = keepers, takers, policy
    self.c = constants.make(region)
    self.world = WorldModel(keepers + takers, self.c)
    self.modes = np.zeros(keepers + takers, np.int64)
    self.commands = np.zeros((keepers + takers, 5))
    self.passing_to = np.full(keepers, -1, np.int64)
    self.kick_dv = np.zeros((keepers + takers, 2))
    self.states = np.zeros((keepers, state_variables_count(keepers, takers)))
    self.teammates = np.zeros((keepers, keepers - 1), np.int64)

  def reset(self) -> None:
    """Forgets any pass under way and any last kick, for a new episode."""
    self.passing_to[:] = -1
    self.kick_dv[:] = 0.0

  def plan(self, observation) -> list[int]:
    """Every player's command for this cycle; returns the forwards at a decision step.

    Their state variables are in `states[i]`; each needs `carry_out(i, action)` before
    the commands are sent.
    """
    world = self.world
    self._heading = observation["self_heading"]
    deciding = team_cycle(
        observation["position"], observation["velocity"], observation["age"],
        observation["self_velocity"], self._heading, self.keepers, self.passing_to, self.c,
        world.position, world.velocity, world.confidence, self.kick_dv, self.modes,
        self.commands, self.states, self.teammates)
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
    world = self.world
    self.modes[i] = possession_command(i + 1, int(action), self.teammates[i], world.position[i],
                                       world.velocity[i], self._heading[i], self.keepers,
                                       self.passing_to, self.c, self.commands, self.kick_dv)

  def act(self, observation, cycle: int):
    """One cycle with the team's own decision policy: (commands, decisions made)."""
    decisions = []
    for i in self.plan(observation):
      state = self.states[i].copy()
      action = self.policy.decide(state, i, cycle)
      try:
        self.carry_out(i, action)
      except ValueError as e:
        raise ValueError(f"decision policy {type(self.policy).__name__}: {e}") from None
      decisions.append(Decision(i, state, int(action), cycle))
    return self.commands, decisions
