"""What each agent perceives: "full" (360°, exact, every cycle), "limited" or "quantised".

"limited" is the server's default see: a 90° cone around body + neck, everything
within 3 m, quantised, every 150 ms.  "quantised" is the keepaway framework's own
setting: the same see with `unrestricted_vision`, 360° but still quantised and every
150 ms.

Every agent's observation has the same fixed shape.  Objects are indexed ball
first, then players (object i + 1 is agent i):

  position  (agents, objects, 2)  last perceived world position, m
  velocity  (agents, objects, 2)  last perceived velocity, m/cycle
  heading   (agents, objects)     last perceived body direction of each player, rad
                                  (the see's facing direction, rounded to 1°; 0 for the ball)
  visible   (agents, objects)     seen in this cycle's see message
  age       (agents, objects)     cycles since last seen (inf: never yet)
  self_position, self_velocity (agents, 2), self_heading and self_neck (agents,):
                                  exact, as sense_body reports them every cycle
  self_kicks      (agents,)       the agent's kicks the server has carried out this
                                  episode (sense_body's kick count: a kick of a ball
                                  out of reach does not count)

An agent's own slot holds its exact velocity and body direction, and its position where its
last see placed it (`_own_slot`; with full vision, every cycle).  Velocities are the server's
stored ones, after the decay; a see reports them as the server's see does: relative to
the seer, the distance change as d_q·round(v_r/d, 0.02) and the direction change rounded
to 0.1°/cycle, turned back along the seen direction and added to the seer's own velocity,
as the framework's world model reads them.  (Objects sensed only by being within 3 m get
the same; the server sends them none.)
"""

import collections
import math

import numpy as np
from dm_env import specs

from keepaway_mj import params
from keepaway_mj.kernels import kernel

VISION = params.VISION
CYCLE_MS = round(params.TIMING.cycle_s * 1000)
EPS = 1e-10            # the server's guard before log(d)
# Kernels take params' numbers as arguments (the `constants` bundle), as every kernel does.
HALF_CONE = math.radians(VISION.cone_deg / 2)
DIR_STEP = math.radians(VISION.dir_step_deg)


def observation_spec(agents: int):
  """The exact spec of the observation dict for `agents` players."""
  objects = agents + 1
  shapes = collections.OrderedDict([
      ("position", ((agents, objects, 2), np.float64)),
      ("velocity", ((agents, objects, 2), np.float64)),
      ("heading", ((agents, objects), np.float64)),
      ("visible", ((agents, objects), np.bool_)),
      ("age", ((agents, objects), np.float64)),
      ("self_position", ((agents, 2), np.float64)),
      ("self_velocity", ((agents, 2), np.float64)),
      ("self_heading", ((agents,), np.float64)),
      ("self_neck", ((agents,), np.float64)),
      ("self_kicks", ((agents,), np.float64)),
  ])
  return collections.OrderedDict(
      (k, specs.Array(shape, dtype, name=k)) for k, (shape, dtype) in shapes.items())


@kernel
def quantise_distance(d, log_step=VISION.dist_log_step, step=VISION.dist_step):
  """The server's distance noise: ln(d) rounded to 0.1, then d rounded to 0.1 m."""
  q = math.exp(np.rint(math.log(d + EPS) / log_step) * log_step)
  return np.rint(q / step) * step


@kernel
def _see_kernel(cycle, sees, pos, vel, heading, neck, position, velocity, facing, last_seen,
                visible, see):
  """Updates each seeing agent's perceptions of every other object in place; `see` holds the
  see's settings (`_see_settings`)."""
  half_cone, visible_distance, dir_step, log_step, step = see[0], see[1], see[2], see[3], see[4]
  dist_chg_step, dir_chg_step = see[5], see[6]
  agents, objects = heading.shape[0], pos.shape[0]
  for i in range(agents):
    if not sees[i]:
      continue
    px, py, h = pos[i + 1, 0], pos[i + 1, 1], heading[i] + neck[i]
    for j in range(objects):
      if j == i + 1:
        continue
      dx, dy = pos[j, 0] - px, pos[j, 1] - py
      d = math.sqrt(dx * dx + dy * dy)
      direction = (math.atan2(dy, dx) - h + math.pi) % (2.0 * math.pi) - math.pi
      if abs(direction) > half_cone and d > visible_distance:
        continue
      dq = quantise_distance(d, log_step, step)
      angle = np.rint(direction / dir_step) * dir_step + h
      position[i, j, 0] = px + dq * math.cos(angle)
      position[i, j, 1] = py + dq * math.sin(angle)
      # The see's velocity: changes of distance and direction relative to the seer,
      # quantised, turned back along the seen direction and added to the seer's own
      # velocity, as the framework reads them (WorldModelUpdate calculateVelocityDynamicObject).
      dist_chg, dir_chg = 0.0, 0.0
      if d > 0.0:
        rvx, rvy = vel[j, 0] - vel[i + 1, 0], vel[j, 1] - vel[i + 1, 1]
        dist_chg = dq * np.rint((rvx * dx + rvy * dy) / (d * d) / dist_chg_step) * dist_chg_step
        dir_chg = np.rint((rvy * dx - rvx * dy) / (d * d) / dir_chg_step) * dir_chg_step
      ca, sa = math.cos(angle), math.sin(angle)
      velocity[i, j, 0] = vel[i + 1, 0] + dist_chg * ca - dir_chg * dq * sa
      velocity[i, j, 1] = vel[i + 1, 1] + dist_chg * sa + dir_chg * dq * ca
      if j > 0:
        # The see's body facing direction, rounded to 1° like every direction.
        body = (heading[j - 1] - h + math.pi) % (2.0 * math.pi) - math.pi
        seen_body = np.rint(body / dir_step) * dir_step + h
        facing[i, j] = (seen_body + math.pi) % (2.0 * math.pi) - math.pi
      last_seen[i, j] = cycle
      visible[i, j] = True


@kernel
def _timed_see(cycle, sees, late, pos, vel, heading, neck, prev_pos, prev_vel, prev_heading,
               prev_neck, position, velocity, facing, last_seen, visible, see):
  """One cycle of sees in one call: `_see_kernel` of this cycle's state for the agents whose
  see came in time, of last cycle's (`prev_*`, then overwritten with this cycle's) for those
  whose see came after their think; then every agent's own slot (`_own_slot`)."""
  n = sees.shape[0]
  now, then = np.zeros(n, np.bool_), np.zeros(n, np.bool_)
  for i in range(n):
    now[i] = sees[i] and not late[i]
    then[i] = sees[i] and late[i]
  _see_kernel(cycle, now, pos, vel, heading, neck, position, velocity, facing, last_seen,
              visible, see)
  if then.any():
    _see_kernel(cycle - 1, then, prev_pos, prev_vel, prev_heading, prev_neck, position,
                velocity, facing, last_seen, visible, see)
  _own_slot(cycle, now, then, pos, vel, heading, prev_pos, position, velocity, facing,
            last_seen, visible)
  prev_pos[:] = pos
  prev_vel[:] = vel
  prev_heading[:] = heading
  prev_neck[:] = neck


@kernel
def _own_slot(cycle, now, then, pos, vel, heading, prev_pos, position, velocity, facing,
              last_seen, visible):
  """Each agent's own slot: its velocity and body direction exact (sense_body, every cycle);
  its position only where a see places it (the server's players localise themselves from the
  flags they see, a few cm off, here exact), with that see's age, `visible` only in the cycle
  the see arrives; between sees the position stays where the last see put it."""
  for i in range(now.shape[0]):
    velocity[i, i + 1] = vel[i + 1]
    facing[i, i + 1] = heading[i]
    if now[i]:
      position[i, i + 1] = pos[i + 1]
      last_seen[i, i + 1] = cycle
    elif then[i]:
      position[i, i + 1] = prev_pos[i + 1]
      last_seen[i, i + 1] = cycle - 1
    visible[i, i + 1] = now[i] or then[i]


def see_schedule(phases_ms: np.ndarray) -> np.ndarray:
  """(3, agents) bool: whether agent a gets a see in cycle k, indexed by k mod 3.

  A see sent at time t (ms) is read at the first cycle boundary at or after t;
  an agent whose see clock starts at offset phase sees at phase + 150·m.
  """
  k = np.arange(3, 6)[:, None]           # cycles 3, 4, 5: rows for k mod 3 = 0, 1, 2
  later = np.floor((CYCLE_MS * k - phases_ms) / VISION.see_period_ms)
  earlier = np.floor((CYCLE_MS * (k - 1) - phases_ms) / VISION.see_period_ms)
  return later > earlier


def late_schedule(phases_ms: np.ndarray) -> np.ndarray:
  """(3, agents) bool: whether the see read in cycle k was sent mid-cycle k − 1, after that
  cycle's think (its content the state of cycle k − 1), indexed by k mod 3.

  In synch mode the server sends (think) 60 ms into each cycle (synch_offset) and sees on
  a 37.5 ms grid; a player whose see clock puts its second see of three cycles past 60 ms
  gets it after it has sent its command, and the framework uses it a cycle later, predicted
  on by one cycle.  Its sees then come fresh, not at all, and late in turn.
  """
  k = np.arange(3, 6)[:, None]
  later = np.floor((CYCLE_MS * k - phases_ms) / VISION.see_period_ms)
  sent = phases_ms + later * VISION.see_period_ms          # the last see sent at or before k
  return see_schedule(phases_ms) & (sent < CYCLE_MS * k)


class _Vision:
  """Shared output assembly."""

  def __init__(self, agents: int, late=None):
    self.agents = agents
    # Which agents' see clocks run in a phase whose mid-cycle see reaches them after their
    # think (`late_schedule`); none by default.
    self._late_agents = np.zeros(agents, bool) if late is None else np.asarray(late, bool)
    if self._late_agents.shape != (agents,):
      raise ValueError(f"late: {agents} flags wanted, got shape {self._late_agents.shape}")
    self._shapes = (agents, agents + 1, 2), (agents, agents + 1)
    self.kicks = np.zeros(agents)     # sense_body's kick counts; the task keeps them

  def episode_ends(self) -> None:
    """Called before the last cycle's `observe` of an episode (nothing to keep here)."""

  def state(self) -> dict:
    """What carries over to the next episode, for a checkpoint (nothing here)."""
    return {}

  def load_state(self, state: dict) -> None:
    """Restores what `state` returned."""
    del state

  def _observation(self, position, velocity, facing, visible, age, pos, vel, heading, neck):
    # Item by item: a third cheaper than OrderedDict(pairs), and this runs every cycle.
    observation = collections.OrderedDict()
    observation["position"], observation["velocity"] = position, velocity
    observation["heading"] = facing
    observation["visible"], observation["age"] = visible, age
    observation["self_position"], observation["self_velocity"] = pos[1:].copy(), vel[1:].copy()
    observation["self_heading"], observation["self_neck"] = heading.copy(), neck.copy()
    observation["self_kicks"] = self.kicks.copy()
    return observation


def _see_settings(half_cone: float) -> np.ndarray:
  """`_see_kernel`'s settings in one array: half the cone, the always-sensed distance, the
  direction step, the distance's log step and step, and the velocity's steps (the distance
  change's relative step, the direction change's in rad)."""
  return np.array([half_cone, VISION.visible_distance, DIR_STEP, VISION.dist_log_step,
                   VISION.dist_step, VISION.dist_chg_step,
                   math.radians(VISION.dir_chg_step_deg)])


@kernel
def _everyone_sees(pos, vel, heading, position, velocity, facing, visible, age):
  """Fills every agent's view with the true positions, velocities and body directions, all
  seen now."""
  for i in range(position.shape[0]):
    position[i] = pos
    velocity[i] = vel
    facing[i, 0] = 0.0
    facing[i, 1:] = heading
    visible[i] = True
    age[i] = 0.0


class FullVision(_Vision):
  """360°, noise-free, every cycle: every agent sees the true state."""

  def reset(self, rng, pos, vel, heading, neck):
    del rng
    return self.observe(0, pos, vel, heading, neck)

  def observe(self, cycle, pos, vel, heading, neck):
    del cycle
    # Fresh arrays every cycle (a caller may keep an observation), filled in one call.
    views, seen = self._shapes
    position, velocity = np.empty(views), np.empty(views)
    facing, visible, age = np.empty(seen), np.empty(seen, np.bool_), np.empty(seen)
    _everyone_sees(pos, vel, heading, position, velocity, facing, visible, age)
    return self._observation(position, velocity, facing, visible, age, pos, vel, heading, neck)


class LimitedVision(_Vision):
  """The server's vision: a 90° cone around body + neck, 3 m all round, quantised, a see
  every 150 ms.

  A see reports the state at the cycle boundary where it is read, but for the agents
  flagged `late`, whose see sent mid-cycle reports the state of the cycle before
  (`late_schedule`).  Distances are
  quantised logarithmically and directions rounded to 1°; a perceived velocity is the
  server's report, quantised changes of distance and direction relative to the seer (see
  the module).  Between sees each agent keeps its last perceptions.
  """

  half_cone = HALF_CONE

  # The state of the last cycle but one of the episode before (position, velocity, heading,
  # neck), which a see sent after that cycle's think reports; None before the first.
  _old = None

  def reset(self, rng, pos, vel, heading, neck):
    n = self.agents
    # One see clock per team, the takers' a fixed lag after the keepers' (the agents flagged
    # `late` are the keepers): the server starts a player's clock as it connects, and the
    # harness connects each team at once: in its message logs the three keepers' sees, and
    # the two takers', always came in the same cycles.  Before 0.8.0 each player drew its
    # own clock, so two takers saw in the same cycles in a third of episodes.
    phases = VISION.see_period_ms // VISION.see_phase_ms
    lag = np.where(self._late_agents, 0, VISION.takers_see_lag_ms // VISION.see_phase_ms)
    ph = (rng.integers(0, phases) + lag) % phases * VISION.see_phase_ms
    self._schedule = see_schedule(ph)
    self._late = late_schedule(ph) & self._late_agents
    self._no_late = np.zeros(n, bool)
    self._position = np.zeros((n, n + 1, 2))
    self._velocity = np.zeros((n, n + 1, 2))
    self._facing = np.zeros((n, n + 1))
    self._last_seen = np.full((n, n + 1), -np.inf)
    self._settings = _see_settings(self.half_cone)
    # The see clocks run on through the referee's reset, whose message wipes the
    # framework's beliefs first (`WorldModel::resetEpisode`; players' logs): an agent whose
    # see falls on this cycle boundary sees the new field; one whose see was sent after the
    # old episode's last think saw the old field a cycle before its end, and takes that see
    # now; the others see nothing until their next see.
    sees, late = self._schedule[0], self._late[0]
    if self._old is None:
      sees, late = sees & ~late, None
      self._prev = (pos.copy(), vel.copy(), heading.copy(), neck.copy())
    else:
      self._prev = self._old
    self._old = None
    # (`_timed_see` then keeps this cycle's state in `_prev`, as "last cycle's".)
    return self._see(0, sees, pos, vel, heading, neck, late)

  def episode_ends(self) -> None:
    self._old = tuple(a.copy() for a in self._prev)

  def state(self) -> dict:
    return {} if self._old is None else {"vision_old": np.stack(
        [self._old[0][:, 0], self._old[0][:, 1], self._old[1][:, 0], self._old[1][:, 1],
         np.r_[0.0, self._old[2]], np.r_[0.0, self._old[3]]])}

  def load_state(self, state: dict) -> None:
    old = state.get("vision_old")
    if old is None:
      self._old = None
      return
    old = np.asarray(old, float)
    if old.shape != (6, self.agents + 1):
      raise ValueError(f"vision_old has shape {old.shape}; this vision's is "
                       f"{(6, self.agents + 1)}")
    self._old = (np.column_stack(old[:2]), np.column_stack(old[2:4]), old[4, 1:].copy(),
                 old[5, 1:].copy())

  def observe(self, cycle, pos, vel, heading, neck):
    return self._see(cycle, self._schedule[cycle % 3], pos, vel, heading, neck,
                     self._late[cycle % 3])

  def _see(self, cycle, sees, pos, vel, heading, neck, late=None):
    n = self.agents
    visible = np.zeros((n, n + 1), np.bool_)
    _timed_see(cycle, sees, self._no_late if late is None else late, pos, vel, heading, neck,
               *self._prev, self._position, self._velocity, self._facing, self._last_seen,
               visible, self._settings)
    return self._observation(self._position.copy(), self._velocity.copy(), self._facing.copy(),
                             visible, cycle - self._last_seen, pos, vel, heading, neck)


class QuantisedVision(LimitedVision):
  """The keepaway framework's setting: the server's see with unrestricted (360°) vision,
  still quantised and every 150 ms."""

  half_cone = math.pi


VISIONS = {"full": FullVision, "limited": LimitedVision, "quantised": QuantisedVision}
