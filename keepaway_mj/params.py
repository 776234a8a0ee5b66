"""Soccer-server constants: the one place a physics number is written.

Server quantities are kept in the server's own units (metres, cycles of 100 ms,
m/cycle, m/cycle²) so they can be checked against
`reference/soccer-server-keepaway.md` line by line; `si_*` helpers convert
them for MuJoCo, which works in seconds.
"""

import dataclasses


@dataclasses.dataclass(frozen=True)
class Timing:
  """The server cycle and how MuJoCo integrates it."""

  cycle_s: float = 0.1          # one server cycle, 100 ms
  substeps: int = 10            # MuJoCo steps per cycle

  @property
  def timestep_s(self) -> float:
    return self.cycle_s / self.substeps


@dataclasses.dataclass(frozen=True)
class Body:
  """Motion constants of one kind of moving object (server v9 values)."""

  radius: float                 # m
  decay: float                  # speed multiplier per cycle
  speed_max: float              # m/cycle
  accel_max: float              # m/cycle²
  rand: float                   # movement noise r: uniform ±r·|v| per component
  mass: float                   # kg; only contacts feel it, damping is scaled by it


@dataclasses.dataclass(frozen=True)
class Kick:
  """The server's kick model."""

  kickable_margin: float = 0.7          # m beyond the touching distance
  power_max: float = 100.0
  power_rate: float = 0.027             # m/cycle² per unit power
  dir_weight: float = 0.25              # effectiveness lost at 180° off the heading
  dist_weight: float = 0.25             # effectiveness lost at the kickable edge


@dataclasses.dataclass(frozen=True)
class Dash:
  """The server's dash model (stamina is effectively off in keepaway)."""

  power_max: float = 100.0
  power_rate: float = 0.006             # m/cycle² per unit power


@dataclasses.dataclass(frozen=True)
class Turn:
  """The server's turn model: turning is slowed by speed."""

  max_deg: float = 180.0                # a command of ±1 asks for ±180°
  inertia_moment: float = 5.0           # actual = commanded / (1 + 5·|v|)


@dataclasses.dataclass(frozen=True)
class Vision:
  """The "limited" vision setting of the server."""

  see_period_ms: int = 150
  cone_deg: float = 90.0                # full width around the heading
  visible_distance: float = 3.0         # always sensed within this range, m
  dist_log_step: float = 0.1            # ln(d) is rounded to this step ...
  dist_step: float = 0.1                # ... then d to this many metres
  dir_step_deg: float = 1.0


@dataclasses.dataclass(frozen=True)
class Coach:
  """The keepaway referee and its start positions."""

  region: float = 20.0                  # side of the square region, m
  taken_cycles: int = 4                 # taker possession that ends an episode
  start_jitter: float = 3.0             # each player starts 0–3 m in from its corner
  ball_inset: float = 4.0               # ball starts this far in from a keeper's corner
  centre_jitter: float = 2.0            # extra keepers (K > 3) start within this of the centre


TIMING = Timing()
BALL = Body(radius=0.085, decay=0.94, speed_max=2.7, accel_max=2.7, rand=0.05, mass=0.45)
# speed_max is the 2001-era 1.0 m/cycle (1.2 in later servers); a full dash settles there.
PLAYER = Body(radius=0.3, decay=0.4, speed_max=1.0, accel_max=1.0, rand=0.1, mass=70.0)
KICK = Kick()
DASH = Dash()
TURN = Turn()
VISION = Vision()
COACH = Coach()

# Derived numbers both the task and the skills use.
TOUCH = PLAYER.radius + BALL.radius                       # 0.385 m: centres when touching
KICKABLE_RADIUS = TOUCH + KICK.kickable_margin            # 1.085 m, centre to centre
KICK_ACCEL_FULL = KICK.power_max * KICK.power_rate        # 2.7 m/cycle at f = 1
DASH_ACCEL_FULL = DASH.power_max * DASH.power_rate        # 0.6 m/cycle²


def damping(body: Body, timing: Timing = TIMING) -> float:
  """Joint damping (N·s/m) that multiplies speed by `body.decay` per cycle.

  Under implicit damping one substep maps v to v·m/(m + dt·b); n substeps give
  decay when b = m·(decay^(−1/n) − 1)/dt.
  """
  n, dt = timing.substeps, timing.timestep_s
  return body.mass * (body.decay ** (-1.0 / n) - 1.0) / dt


def dash_force(accel: float, body: Body = PLAYER, timing: Timing = TIMING) -> float:
  """Constant force (N) that adds `accel` m/cycle to a resting body's speed in one cycle.

  Under damping b a constant force F drives v toward F/b, so one cycle from rest
  ends at (F/b)·(1 − decay); hence a full dash settles at accel/(1 − decay).
  """
  terminal_m_per_cycle = accel / (1.0 - body.decay)
  return damping(body, timing) * terminal_m_per_cycle / timing.cycle_s


@dataclasses.dataclass(frozen=True)
class Framework:
  """Numbers of the keepaway player framework's skills (reference, "Skills")."""

  hold_distance: float = 0.875          # m from the body centre to the held ball
  shield_range: float = 5.0             # shield when the nearest opponent is this close, m
  shield_step_deg: float = 45.0         # the held ball moves round the body at most this per cycle
  pass_arrival_speed: float = 1.2       # m/cycle at the receiver
  getopen_grid: int = 5                 # candidates per side
  getopen_span: float = 0.7             # of the region, centred
  pass_cone: float = 0.3                # perpendicular / along-line distance that blocks a pass
  hand2001_hold_range: float = 10.0     # no taker this close: hold
  hand2005_hold_range: float = 5.0
  hand2005_threshold: float = 90.0      # metres ×4 plus degrees
  hand2005_dist_weight: float = 4.0
  confidence_decay: float = 0.95        # per cycle since an object was last seen
  lost_confidence: float = 0.85        # below this an object counts as lost and is looked for
  intercept_horizon: int = 60           # cycles of ball path predicted


FRAMEWORK = Framework()


def substep_displacement(decay: float, timing: Timing = TIMING) -> float:
  """Metres an object starting a cycle at 1 m/cycle moves in that cycle, under MuJoCo damping.

  Implicit damping multiplies the speed by q = decay^(1/n) each substep before the
  position moves, so the cycle covers (1/n)·Σ q^i, i = 1..n, of the starting speed.
  """
  n = timing.substeps
  q = decay ** (1.0 / n)
  return sum(q ** i for i in range(1, n + 1)) / n
