"""Soccer-server constants: the one place a physics or framework number is written.

Server quantities are kept in the server's own units (metres, cycles of 100 ms,
m/cycle, m/cycle², degrees) so they can be checked against
`reference/soccer-server-keepaway.md` line by line.  `damping` converts a decay into
the MuJoCo joint damping that reproduces it; `keepaway_mj.field` writes it into the
model and `keepaway_mj.constants` gathers the numbers the numba kernels take.
"""

import dataclasses


@dataclasses.dataclass(frozen=True)
class Timing:
  """The server cycle: one explicit-Euler MuJoCo step of 100 ms each."""

  cycle_s: float = 0.1


@dataclasses.dataclass(frozen=True)
class Body:
  """Motion constants of one kind of moving object (server v9 values)."""

  radius: float                 # m
  decay: float                  # speed multiplier per cycle
  speed_max: float              # m/cycle
  accel_max: float              # m/cycle²
  rand: float                   # movement noise r: length U(0, r·|v|), uniform angle (v12 on)
  mass: float                   # kg; only the damping is scaled by it (contacts are off)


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
  """The server's dash model (stamina is effectively off in keepaway: effort stays 1)."""

  power_max: float = 100.0
  power_rate: float = 0.006             # m/cycle² per unit power


@dataclasses.dataclass(frozen=True)
class Turn:
  """The server's turn and turn_neck."""

  moment_max_deg: float = 180.0         # a command of ±1 asks for ±180°
  inertia_moment: float = 5.0           # actual = (1 + u)·moment / (1 + 5·|v|)
  neck_max_deg: float = 90.0            # the neck stays within ±90° of the body


@dataclasses.dataclass(frozen=True)
class Collision:
  """The server's collision rule (since v7.09)."""

  passes: int = 10                      # overlaps are split apart up to this many times
  bounce: float = -0.1                  # a collided object's velocity is multiplied by this
  eps: float = 1e-10                    # each half of a split is (r_a + r_b)/2 + eps, m
  widen: float = 1.0001                 # ... widened by this factor while still overlapping
  widen_steps: int = 10                 # ... at most this many times


@dataclasses.dataclass(frozen=True)
class Vision:
  """The server's see messages ("limited" and "quantised")."""

  see_period_ms: int = 150
  see_phase_ms: int = 50                # agents' see clocks are offset in steps of 50 ms
  # A player's see clock starts as it connects, and a team's players connect together: in
  # the harness's server runs each team's players see in the same cycles, the takers' clock
  # this far after the keepers' (message logs, 4 runs of 4; see `vision.LimitedVision.reset`).
  takers_see_lag_ms: int = 50
  cone_deg: float = 90.0                # full width around body + neck ("limited")
  visible_distance: float = 3.0         # always sensed within this range, m
  dist_log_step: float = 0.1            # ln(d) is rounded to this step ...
  dist_step: float = 0.1                # ... then d to this many metres
  dir_step_deg: float = 1.0
  # A seen object's velocity comes as changes relative to the seer (visualsenderplayer.cpp,
  # QuantizeObservation::calcVel): the radial one as d_q * round(v_r / d, 0.02), the
  # direction's as round(v_t / d in deg, 0.1), the server's default quantize_step_dir.
  dist_chg_step: float = 0.02
  dir_chg_step_deg: float = 0.1


@dataclasses.dataclass(frozen=True)
class Coach:
  """The keepaway referee (`KeepawayRef`) and its start positions, for a 20 m region.

  On another region size the start geometry is scaled by region / 20 m.
  """

  region: float = 20.0                  # side of the square region, m
  taken_cycles: int = 4                 # taker possession that ends an episode
  start_jitter: float = 3.0             # each player starts 0–3 m in from its corner
  ball_inset: float = 4.0               # the ball starts this far in from the (−,−) corner
  centre_jitter: float = 1.0            # a fourth or later keeper starts within ±1 m of the centre
  # The server's default half (ServerParam::HALF_TIME), which keepaway switches off (half_time=-1).
  half_time_s: float = 300.0


TIMING = Timing()
BALL = Body(radius=0.085, decay=0.94, speed_max=2.7, accel_max=2.7, rand=0.05, mass=0.45)
# speed_max is the 2001-era 1.0 m/cycle (1.2 in later servers); a full dash settles there anyway.
PLAYER = Body(radius=0.3, decay=0.4, speed_max=1.0, accel_max=1.0, rand=0.1, mass=70.0)
KICK = Kick()
DASH = Dash()
TURN = Turn()
COLLISION = Collision()
VISION = Vision()
COACH = Coach()

# Derived numbers both the task and the skills use.
TOUCH = PLAYER.radius + BALL.radius                       # 0.385 m: centres when touching
KICKABLE_RADIUS = TOUCH + KICK.kickable_margin            # 1.085 m, centre to centre
KICK_ACCEL_FULL = KICK.power_max * KICK.power_rate        # 2.7 m/cycle at f = 1
DASH_ACCEL_FULL = DASH.power_max * DASH.power_rate        # 0.6 m/cycle²


def damping(body: Body, timing: Timing = TIMING) -> float:
  """Joint damping (N·s/m) under which one Euler step of a cycle multiplies qvel by `body.decay`.

  With `eulerdamp` disabled, MuJoCo's Euler step maps qvel to qvel·(1 − Δt·b/m), so
  b = m·(1 − decay)/Δt.
  """
  return body.mass * (1.0 - body.decay) / timing.cycle_s


@dataclasses.dataclass(frozen=True)
class Framework:
  """Numbers of the keepaway player framework's skills (reference, "Skills")."""

  hold_distance: float = 0.875          # m from the predicted body position to the held ball (0.7 + radii)
  taker_hold_distance: float = 0.595    # holdBall(0.3): the taker keeps the ball closer
  hold_turn_distance: float = 0.3       # ball this close to the test point: turn instead of kicking
  hold_ratio: float = 0.7               # holdBall(0.7)'s argument, the keepers' (its "already there" test)
  taker_hold_ratio: float = 0.3         # holdBall(0.3), the takers'
  hold_turn_reach: float = 0.85         # × kickable radius: the turn keeps the ball this near
  pitch_half_length: float = 52.5       # m: the opponent goal's x in the team's frame
  pitch_half_width: float = 34.0        # m: the pitch an interception search stays on
  freeze_speed: float = 0.1             # m/cycle: a ball one kick cannot place is stopped only if faster
  freeze_reach_fraction: float = 0.8    # × kickable radius: a stopped ball this near the next body position will do
  freeze_fallback_fraction: float = 0.7  # × kickable radius: else kick it to this far from there
  freeze_fallback_margin: float = 0.1   # m: ... or this much nearer than it is
  shield_range: float = 5.0             # shield from the opponent nearest the ball within this, m
  hold_offset_deg: float = 45.0         # the held ball's spot, turned from straight away from the opponent
  pass_arrival_speed: float = 1.2       # m/cycle at the receiver
  pass_full_power_fraction: float = 0.85   # kick at full power if the ball still leaves this fast
  pass_power_margin: float = 1.05       # one kick may ask this much of the power available ...
  pass_power_margin_pressed: float = 1.3   # ... or this much with an opponent close
  pass_pressed_range: float = 2.0       # m: an opponent this close to the ball counts as pressing
  front_distance: float = 0.497         # m: kickBallCloseToBody(0)'s spot ahead of the body (0.16 + radii)
  getopen_grid: int = 5                 # candidates per side
  getopen_span: float = 0.7             # of the region, centred
  getopen_face_range: float = 1.5       # m: this close to the point, turn to face the ball
  pass_cone: float = 0.3                # perpendicular / along-line distance that blocks a pass
  hand2001_hold_range: float = 10.0     # no taker this close: hold
  hand2005_hold_range: float = 5.0
  hand2005_threshold: float = 90.0      # metres ×4 plus degrees
  hand2005_dist_weight: float = 4.0
  confidence_cycles: float = 100.0      # confidence = 1 − age/100
  lost_confidence: float = 0.9          # the ball counts as lost below this
  known_confidence: float = 0.88        # a player believed with less is ignored
  move_angle_deg: float = 7.0           # moveToPos: dash if the target is this close to the body line
  move_turn_limit: int = 5              # directTowards counts at most this many turns ...
  move_brake_turns: int = 3             # ... and with this many or more, moveToPos brakes first
  intercept_horizon: int = 30           # cycles an interception looks ahead
  intercept_line_factor: float = 0.9    # × kickable radius: a point this close to the body line needs no turn
  intercept_backward_range: float = 2.5  # m: dash backward to a point this close behind
  intercept_settle: float = 0.5         # m: coasting this near the interception point, turn to 0°
  intercept_coast_cycles: int = 4       # the body line runs through the coast point of at most this many cycles
  intercept_backward_cycles: int = 4    # fewer cycles to go than this: a close point may be run to backward
  # predictCommandToInterceptBall's choice among the interceptions it finds.
  intercept_window: int = 20            # cycles searched past the first interception
  intercept_keep_distance: float = 1.0  # m: last cycle's point is kept for a ball position this near it ...
  intercept_keep_speed: float = 0.6     # m/cycle: ... while the ball moves faster than this ...
  intercept_keep_margin: float = 0.7    # × kickable radius: ... and is reached there this near
  intercept_safe_margin: float = 0.5    # × kickable radius: a later point is safer until one is reached this near
  intercept_safe_window: int = 3        # cycles after the first (or kept) interception a safer point may come
  intercept_switch_cycles: int = 2      # the kept point gives way to a safest point more than this many cycles later
  intercept_forget_cycles: int = 2      # the kept point is forgotten after this many cycles without a search
  reach_margin_share: float = 0.1       # ours: × kickable margin kept in hand when judging who reaches the ball
  hold_range_near: float = 10.0         # beyond this distance the body-line tolerance is ...
  intercept_line_near_factor: float = 2.0   # ... this × kickable radius (not × intercept_line_factor) ...
  hold_range_far: float = 20.0          # ... and beyond this one ...
  intercept_line_far_factor: float = 3.0    # ... this (predictCommandTurnTowards' dRatioTurn)
  mark_fraction: float = 0.3            # a marking taker stands this far from its keeper toward the ball
  # interceptClose (BasicPlayer.cc `interceptClose`, `collideWithBall`), which replaces the
  # interception's command when the interception is fewer than 3 cycles away
  # (WorldModelPredict.cc `predictCommandToInterceptBall`: `iMinCyclesBall < 3`).
  close_intercept_cycles: int = 3
  close_margin_share: float = 1.0 / 6.0  # the dash's target circle round the ball: radii + margin/6
  close_dash_fraction: float = 0.95     # × kickable radius: one dash must end this near the ball
  close_turn_fraction: float = 0.8      # × kickable radius: after a turn (or a brake) the ball this near
  close_heading_deg: float = 25.0       # the body this near team-frame 0°: the turn is good enough
  close_opponent_range: float = 3.0     # m: an opponent this near the player: dash to the ball at once


FRAMEWORK = Framework()
