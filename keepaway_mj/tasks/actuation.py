"""The server's commands: dash, kick, turn, speed caps and movement noise.

One numba kernel applies a whole cycle's commands straight to MuJoCo's state
arrays, because this runs every cycle and numpy's per-call cost on 6 objects
would exceed the physics itself.  In the server's order: the kick's acceleration
(clipped to accel_max) is added to the ball, speeds are clipped to speed_max,
movement noise is added, and MuJoCo then moves and decays everything.

A kick and a turn act at once, as in the server.  A dash is a constant force over
the cycle, so joint damping carries the player toward the server's terminal speed
and a full dash gives v ← 0.4·v + 0.6 m/cycle, cycle for cycle.
"""

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from keepaway_mj import params, server
from keepaway_mj.server import clip_norm, wrap_angle


class Constants(NamedTuple):
  """Server numbers the kernel needs, in m, m/cycle and radians."""

  cycle_s: float
  kickable_radius: float
  touch: float                  # centre distance of a touching player and ball
  kickable_margin: float
  kick_dir_weight: float
  kick_dist_weight: float
  kick_accel_full: float        # m/cycle² of a full-power kick at f = 1
  dash_force_full: float        # N of a full-power dash
  turn_full: float              # radians of a ±1 turn command
  turn_inertia: float
  ball_accel_max: float
  ball_speed_max: float
  player_speed_max: float
  ball_rand: float
  player_rand: float


CONSTANTS = Constants(
    cycle_s=params.TIMING.cycle_s,
    kickable_radius=params.KICKABLE_RADIUS,
    touch=params.TOUCH,
    kickable_margin=params.KICK.kickable_margin,
    kick_dir_weight=params.KICK.dir_weight,
    kick_dist_weight=params.KICK.dist_weight,
    kick_accel_full=params.KICK_ACCEL_FULL,
    dash_force_full=params.dash_force(params.DASH_ACCEL_FULL),
    turn_full=math.radians(params.TURN.max_deg),
    turn_inertia=params.TURN.inertia_moment,
    ball_accel_max=params.BALL.accel_max,
    ball_speed_max=params.BALL.speed_max,
    player_speed_max=params.PLAYER.speed_max,
    ball_rand=params.BALL.rand,
    player_rand=params.PLAYER.rand,
)


@njit(cache=True)
def kick_effectiveness(distance, angle, c):
  """The server's kick factor f in [0.5, 1] for a ball `distance` m away, `angle` rad off the heading."""
  return server.kick_effectiveness(distance, angle, c.touch, c.kickable_margin,
                                   c.kick_dir_weight, c.kick_dist_weight)


@njit(cache=True)
def _noisy(vx, vy, rand, u):
  """Adds the server's movement noise: a uniform draw in ±rand·|v| per component."""
  amplitude = rand * math.sqrt(vx * vx + vy * vy)
  return vx + (2.0 * u[0] - 1.0) * amplitude, vy + (2.0 * u[1] - 1.0) * amplitude


@njit(cache=True)
def apply_commands(action, qpos, qvel, qfrc, xy_qpos, xy_dof, heading_qpos, heading_dof,
                   noise, c):
  """Applies one cycle of commands to MuJoCo's state in place.

  Args:
    action: (players, 5) rows of [dash_x, dash_y, kick_x, kick_y, turn] in [-1, 1].
    qpos, qvel, qfrc: MuJoCo's qpos, qvel and qfrc_applied (velocities in m/s).
    xy_qpos, xy_dof: (1 + players, 2) indices of each object's x and y joints.
    heading_qpos, heading_dof: (players,) indices of each player's heading joint.
    noise: (1 + players, 2) uniform draws in [0, 1), or an empty array for no noise.
    c: `Constants`.
  """
  players = action.shape[0]
  bx, by = qpos[xy_qpos[0, 0]], qpos[xy_qpos[0, 1]]
  ax, ay = 0.0, 0.0
  for i in range(players):
    kx, ky = clip_norm(action[i, 2], action[i, 3], 1.0)
    dx, dy = bx - qpos[xy_qpos[i + 1, 0]], by - qpos[xy_qpos[i + 1, 1]]
    distance = math.sqrt(dx * dx + dy * dy)
    if (kx != 0.0 or ky != 0.0) and distance <= c.kickable_radius:
      angle = wrap_angle(math.atan2(dy, dx) - qpos[heading_qpos[i]])
      gain = c.kick_accel_full * kick_effectiveness(distance, angle, c)
      ax += kx * gain
      ay += ky * gain
  # Kicks from several players add up before the cap, as in the server.
  ax, ay = clip_norm(ax, ay, c.ball_accel_max)
  vx = qvel[xy_dof[0, 0]] * c.cycle_s + ax
  vy = qvel[xy_dof[0, 1]] * c.cycle_s + ay
  vx, vy = clip_norm(vx, vy, c.ball_speed_max)
  if noise.shape[0] > 0:
    vx, vy = _noisy(vx, vy, c.ball_rand, noise[0])
  qvel[xy_dof[0, 0]] = vx / c.cycle_s
  qvel[xy_dof[0, 1]] = vy / c.cycle_s
  for i in range(players):
    vx, vy = qvel[xy_dof[i + 1, 0]] * c.cycle_s, qvel[xy_dof[i + 1, 1]] * c.cycle_s
    speed = math.sqrt(vx * vx + vy * vy)
    turn = action[i, 4] * c.turn_full / (1.0 + c.turn_inertia * speed)
    qpos[heading_qpos[i]] = wrap_angle(qpos[heading_qpos[i]] + turn)
    qvel[heading_dof[i]] = 0.0
    vx, vy = clip_norm(vx, vy, c.player_speed_max)
    if noise.shape[0] > 0:
      vx, vy = _noisy(vx, vy, c.player_rand, noise[i + 1])
    qvel[xy_dof[i + 1, 0]] = vx / c.cycle_s
    qvel[xy_dof[i + 1, 1]] = vy / c.cycle_s
    dash_x, dash_y = clip_norm(action[i, 0], action[i, 1], 1.0)
    qfrc[xy_dof[i + 1, 0]] = dash_x * c.dash_force_full
    qfrc[xy_dof[i + 1, 1]] = dash_y * c.dash_force_full
