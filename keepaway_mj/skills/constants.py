"""The numbers the skills use, gathered from `params` for the numba kernels."""

import math
from typing import NamedTuple

from keepaway_mj import params

F = params.FRAMEWORK


class SkillConstants(NamedTuple):
  """Server and framework numbers in m, m/cycle and radians."""

  kickable_radius: float
  touch: float                  # centre distance of a touching player and ball
  kickable_margin: float
  kick_dir_weight: float
  kick_dist_weight: float
  kick_accel_full: float        # m/cycle of a full kick at f = 1
  ball_speed_max: float
  ball_decay: float
  ball_step: float              # m a ball at 1 m/cycle covers in one cycle
  player_decay: float
  player_step: float            # the same for a coasting player
  dash_accel_full: float        # m/cycle² of a full dash
  player_speed: float           # m/cycle a full dash settles at
  turn_full: float
  turn_inertia: float
  hold_distance: float
  shield_range: float
  shield_step: float
  pass_arrival_speed: float
  getopen_grid: int
  getopen_half_span: float      # m either side of the centre
  pass_cone: float
  confidence_decay: float
  lost_confidence: float
  intercept_horizon: int


def make(region: float) -> SkillConstants:
  """The constants for a square region of side `region` metres."""
  return SkillConstants(
      kickable_radius=params.KICKABLE_RADIUS,
      touch=params.TOUCH,
      kickable_margin=params.KICK.kickable_margin,
      kick_dir_weight=params.KICK.dir_weight,
      kick_dist_weight=params.KICK.dist_weight,
      kick_accel_full=params.KICK_ACCEL_FULL,
      ball_speed_max=params.BALL.speed_max,
      ball_decay=params.BALL.decay,
      ball_step=params.substep_displacement(params.BALL.decay),
      player_decay=params.PLAYER.decay,
      player_step=params.substep_displacement(params.PLAYER.decay),
      dash_accel_full=params.DASH_ACCEL_FULL,
      player_speed=params.DASH_ACCEL_FULL / (1.0 - params.PLAYER.decay),
      turn_full=math.radians(params.TURN.max_deg),
      turn_inertia=params.TURN.inertia_moment,
      hold_distance=F.hold_distance,
      shield_range=F.shield_range,
      shield_step=math.radians(F.shield_step_deg),
      pass_arrival_speed=F.pass_arrival_speed,
      getopen_grid=F.getopen_grid,
      getopen_half_span=F.getopen_span * region / 2,
      pass_cone=F.pass_cone,
      confidence_decay=F.confidence_decay,
      lost_confidence=F.lost_confidence,
      intercept_horizon=F.intercept_horizon,
  )
