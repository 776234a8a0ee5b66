"""The one bundle of numbers the numba kernels take, built from `params` for a region size.

The task's command and collision kernels and the skills all read this one bundle, so one
compiled kernel serves every region size.  Units: m, m/cycle, m/cycle², radians.

`make` returns a one-element structured array: numba unboxes it in about 0.3 µs,
against about 4 µs for a NamedTuple of this size, and the kernels run every cycle; every
bundle shares one dtype object, as numba needs for that speed (see `_dtype`).
A kernel called from Python takes the array and reads its record `c = bundle[0]`;
kernels called from kernels take the record.  Python reads a value as
`bundle["name"][0]`.
"""

import dataclasses
import functools
import math
from typing import NamedTuple

import numpy as np

from keepaway_mj import params

F = params.FRAMEWORK


class Constants(NamedTuple):
  """Server and framework numbers for one region size."""

  cycle_s: float
  # The server.
  ball_radius: float
  player_radius: float
  kickable_radius: float
  touch: float                  # centre distance of a touching player and ball
  kickable_margin: float
  kick_dir_weight: float
  kick_dist_weight: float
  kick_accel_full: float        # m/cycle² of a full-power kick at f = 1
  dash_accel_full: float        # m/cycle² of a full-power dash
  turn_full: float              # radians of a ±1 turn or turn_neck command
  turn_inertia: float
  neck_max: float
  ball_decay: float
  player_decay: float
  ball_accel_max: float
  player_accel_max: float
  ball_speed_max: float
  player_speed_max: float
  ball_rand: float
  player_rand: float
  collision_passes: int
  collision_bounce: float
  collision_eps: float
  collision_widen: float
  collision_widen_steps: int
  # The framework's skills.
  hold_distance: float
  taker_hold_distance: float
  hold_turn_distance: float
  freeze_speed: float
  freeze_reach_fraction: float
  freeze_fallback_fraction: float
  freeze_fallback_margin: float
  shield_range: float
  hold_offset: float
  pass_arrival_speed: float
  pass_full_power_fraction: float
  pass_power_margin: float
  pass_power_margin_pressed: float
  pass_pressed_range: float
  front_distance: float
  getopen_grid: int
  getopen_half_span: float      # m either side of the centre
  getopen_face_range: float
  pass_cone: float
  confidence_cycles: float
  lost_confidence: float
  known_confidence: float
  move_angle: float
  move_turn_limit: int
  move_brake_turns: int
  intercept_horizon: int
  intercept_line_factor: float
  intercept_backward_range: float
  hold_range_near: float
  intercept_line_near_factor: float
  hold_range_far: float
  intercept_line_far_factor: float
  mark_fraction: float
  hold_ratio: float
  taker_hold_ratio: float
  hold_turn_reach: float
  pitch_half_length: float
  pitch_half_width: float
  intercept_settle: float
  intercept_coast_cycles: int
  intercept_backward_cycles: int
  intercept_window: int
  intercept_keep_distance: float
  intercept_keep_speed: float
  intercept_keep_margin: float
  intercept_safe_margin: float
  intercept_safe_window: int
  intercept_switch_cycles: int
  intercept_forget_cycles: int
  reach_margin_share: float
  close_intercept_cycles: int
  close_margin_share: float
  close_dash_fraction: float
  close_turn_fraction: float
  close_heading: float
  close_opponent_range: float


def make(region: float = params.COACH.region) -> np.ndarray:
  """The constants for a square region of side `region` metres, as a (1,) structured array."""
  values = _values(region)
  return np.array([tuple(values)], _dtype(tuple(isinstance(v, int) for v in values)))


@functools.cache
def _dtype(integers: tuple) -> np.dtype:
  """One dtype object for every bundle.  numba's dispatcher knows a record dtype it has seen
  by identity; an equal dtype in a new object costs it a 2 µs comparison on every call."""
  return np.dtype([(name, np.int64 if integer else np.float64)
                   for name, integer in zip(Constants._fields, integers)])


def _values(region: float) -> Constants:
  bodies = {f"{who}_{name}": getattr(body, name)
            for who, body in (("ball", params.BALL), ("player", params.PLAYER))
            for name in ("radius", "decay", "accel_max", "speed_max", "rand")}
  # The framework's numbers keep their params names; only these two change unit or scale.
  framework = {f.name: getattr(F, f.name) for f in dataclasses.fields(F)
               if f.name in Constants._fields}
  framework.update(getopen_half_span=F.getopen_span * region / 2,
                   move_angle=math.radians(F.move_angle_deg),
                   hold_offset=math.radians(F.hold_offset_deg),
                   close_heading=math.radians(F.close_heading_deg))
  return Constants(
      **framework,
      **bodies,
      cycle_s=params.TIMING.cycle_s,
      kickable_radius=params.KICKABLE_RADIUS,
      touch=params.TOUCH,
      kickable_margin=params.KICK.kickable_margin,
      kick_dir_weight=params.KICK.dir_weight,
      kick_dist_weight=params.KICK.dist_weight,
      kick_accel_full=params.KICK_ACCEL_FULL,
      dash_accel_full=params.DASH_ACCEL_FULL,
      turn_full=math.radians(params.TURN.moment_max_deg),
      turn_inertia=params.TURN.inertia_moment,
      neck_max=math.radians(params.TURN.neck_max_deg),
      collision_passes=params.COLLISION.passes,
      collision_bounce=params.COLLISION.bounce,
      collision_eps=params.COLLISION.eps,
      collision_widen=params.COLLISION.widen,
      collision_widen_steps=params.COLLISION.widen_steps,
  )
