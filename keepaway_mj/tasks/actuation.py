"""The server's cycle: one body command per player, turn_neck, motion, noise and collisions.

Two numba kernels act straight on MuJoCo's state arrays, because this runs every
cycle and numpy's per-call cost on a handful of objects would exceed the physics.

`apply_commands` runs before the MuJoCo step, in the server's order: turns and neck
turns act at once; kicks (summed over players) and dashes become accelerations,
which are clipped to accel_max and added to the stored velocity; a speed that was
accelerated is clipped to speed_max; movement noise is added.  It then writes qvel
so that the one Euler step moves each object by exactly that velocity and leaves
it multiplied by the decay.  `collide` runs after the step: the server's
split-apart rule, then a velocity × −0.1 for every object that collided.

MuJoCo's qvel therefore holds, between cycles, the velocity *before* this cycle's
decay (m/s); the server's stored velocity is decay · qvel · Δt.
"""

import math

import numpy as np

from keepaway_mj import server
from keepaway_mj.kernels import kernel
from keepaway_mj.server import DASH, KICK, TURN, clip_norm, turn_angle, wrap_angle


@kernel
def _noisy(vx, vy, rand, u0, u1):
  """Adds the server's movement noise (`MPObject::noise`, polar since v12): a vector of
  length uniform in [0, rand·|v|] at a uniform angle."""
  length = u0 * rand * math.sqrt(vx * vx + vy * vy)
  angle = (2.0 * u1 - 1.0) * math.pi
  return vx + length * math.cos(angle), vy + length * math.sin(angle)


@kernel
def _accelerate(vx, vy, ax, ay, accel_max, speed_max):
  """Clips the acceleration, adds it and, if there was one, clips the speed (server order)."""
  if ax == 0.0 and ay == 0.0:
    return vx, vy
  ax, ay = clip_norm(ax, ay, accel_max)
  return clip_norm(vx + ax, vy + ay, speed_max)


@kernel
def apply_commands(command, power, direction, neck_moment, qpos, qvel, xy_qpos, xy_dof,
                   heading_qpos, neck_qpos, noise, bundle, kicks):
  """Applies one cycle's commands to MuJoCo's state in place, ready for one Euler step.

  Args:
    command: (players,) ints: 0 none, 1 dash, 2 turn, 3 kick.
    power, direction, neck_moment: (players,) in [-1, 1] (×100 power, ×180°).
    qpos, qvel: MuJoCo's arrays (qvel in m/s, holding last cycle's pre-decay velocity).
    xy_qpos, xy_dof: (1 + players, 2) indices of each object's x and y joints.
    heading_qpos, neck_qpos: (players,) indices of each player's heading and neck joints.
    noise: (3·players + 2,) uniform draws in [0, 1): movement noise for every object,
      then each player's turn noise; or an empty array for no noise.
    bundle: `constants.make()`'s array.
    kicks: (players,) each player's count of kicks carried out, raised in place as the server
      counts them for sense_body (`Player::kick`: a kick of a ball out of reach is a fault).
  """
  c = bundle[0]
  players = command.shape[0]
  noisy = noise.shape[0] > 0
  dt = c.cycle_s
  bx, by = qpos[xy_qpos[0, 0]], qpos[xy_qpos[0, 1]]
  ax, ay = 0.0, 0.0
  for i in range(players):
    h = qpos[heading_qpos[i]]
    vx = qvel[xy_dof[i + 1, 0]] * dt * c.player_decay
    vy = qvel[xy_dof[i + 1, 1]] * dt * c.player_decay
    dvx, dvy = 0.0, 0.0
    if command[i] == TURN:
      u = 2.0 * noise[2 * (players + 1) + i] - 1.0 if noisy else 0.0
      moment = (1.0 + c.player_rand * u) * direction[i] * c.turn_full
      h = wrap_angle(h + turn_angle(moment, math.sqrt(vx * vx + vy * vy), c.turn_inertia))
      qpos[heading_qpos[i]] = h
    elif command[i] == DASH:
      a = power[i] * c.dash_accel_full
      dvx, dvy = a * math.cos(h), a * math.sin(h)
    elif command[i] == KICK:
      dx, dy = bx - qpos[xy_qpos[i + 1, 0]], by - qpos[xy_qpos[i + 1, 1]]
      distance = math.sqrt(dx * dx + dy * dy)
      if distance <= c.kickable_radius:
        kicks[i] += 1.0
      if distance <= c.kickable_radius and power[i] != 0.0:   # out of reach, it does nothing
        f = server.kick_effectiveness(distance, wrap_angle(math.atan2(dy, dx) - h), c.touch,
                                      c.kickable_margin, c.kick_dir_weight, c.kick_dist_weight)
        a = power[i] * c.kick_accel_full * f
        angle = h + direction[i] * c.turn_full
        ax += a * math.cos(angle)
        ay += a * math.sin(angle)
    # turn_neck goes with any body command; the neck stays within ±90° of the body.
    neck = qpos[neck_qpos[i]] + neck_moment[i] * c.turn_full
    qpos[neck_qpos[i]] = max(-c.neck_max, min(c.neck_max, neck))
    vx, vy = _accelerate(vx, vy, dvx, dvy, c.player_accel_max, c.player_speed_max)
    if noisy:
      vx, vy = _noisy(vx, vy, c.player_rand, noise[2 * i + 2], noise[2 * i + 3])
    # The step multiplies qvel by the decay before it moves the position, so divide it out.
    qvel[xy_dof[i + 1, 0]] = vx / (dt * c.player_decay)
    qvel[xy_dof[i + 1, 1]] = vy / (dt * c.player_decay)
  # Kicks from several players add up before the clip, as in the server.
  vx = qvel[xy_dof[0, 0]] * dt * c.ball_decay
  vy = qvel[xy_dof[0, 1]] * dt * c.ball_decay
  vx, vy = _accelerate(vx, vy, ax, ay, c.ball_accel_max, c.ball_speed_max)
  if noisy:
    vx, vy = _noisy(vx, vy, c.ball_rand, noise[0], noise[1])
  qvel[xy_dof[0, 0]] = vx / (dt * c.ball_decay)
  qvel[xy_dof[0, 1]] = vy / (dt * c.ball_decay)


@kernel
def _overlapping(qpos, xy_qpos, c):
  """Whether any ball–player or player–player pair overlaps."""
  n = xy_qpos.shape[0]
  for a in range(n):
    ra = c.ball_radius if a == 0 else c.player_radius
    for b in range(max(a + 1, 1), n):
      reach = ra + c.player_radius
      dx = qpos[xy_qpos[b, 0]] - qpos[xy_qpos[a, 0]]
      dy = qpos[xy_qpos[b, 1]] - qpos[xy_qpos[a, 1]]
      if not dx * dx + dy * dy >= reach * reach:     # as `collide` tests it, NaN overlapping
        return True
  return False


@kernel
def _split(ax, ay, bx, by, reach, c):
  """Where the server puts an overlapping pair: (a's x, y, b's x, y), as its `calcCollisionPos`.

  Coincident objects (which the server parts at a random angle) are parted along x.
  """
  mx, my = (ax + bx) / 2.0, (ay + by) / 2.0
  pax, pay, pbx, pby = ax - mx, ay - my, bx - mx, by - my
  half = reach / 2.0 + c.collision_eps
  ra, rb = math.sqrt(pax * pax + pay * pay), math.sqrt(pbx * pbx + pby * pby)
  if (ax == bx and ay == by) or (ra < c.collision_eps and rb < c.collision_eps):
    pax, pay, pbx, pby = -half, 0.0, half, 0.0
  else:
    sa, sb = half / max(ra, c.collision_eps), half / max(rb, c.collision_eps)
    pax, pay, pbx, pby = pax * sa, pay * sa, pbx * sb, pby * sb
  for _ in range(c.collision_widen_steps):
    dx, dy = (mx + pbx) - (mx + pax), (my + pby) - (my + pay)
    if not dx * dx + dy * dy < reach * reach:
      break
    w = c.collision_widen
    pax, pay, pbx, pby = pax * w, pay * w, pbx * w, pby * w
  return mx + pax, my + pay, mx + pbx, my + pby


@kernel
def collide(qpos, qvel, xy_qpos, xy_dof, bundle):
  """The server's collisions on the moved objects, in place; returns how many objects collided.

  Every overlapping ball–player and player–player pair is split apart along the line
  of centres to (r_a + r_b)/2 + `collision_eps` on each side of its midpoint (widened
  by `collision_widen`, at most `collision_widen_steps` times, while rounding leaves
  it overlapping); an object in several pairs moves to the mean of its split
  positions.  This repeats until nothing overlaps, at most `collision_passes` times.
  Then every object that collided has its velocity multiplied by `collision_bounce`.
  The eps matters: a pair split to exactly r_a + r_b could overlap again by rounding
  in the next pass of a crowd and be split again, where the server's is left alone.
  """
  c = bundle[0]
  n = xy_qpos.shape[0]
  if not _overlapping(qpos, xy_qpos, c):
    return 0            # the usual cycle: skips the allocations below
  x, y = np.empty(n), np.empty(n)
  for k in range(n):
    x[k], y[k] = qpos[xy_qpos[k, 0]], qpos[xy_qpos[k, 1]]
  collided = np.zeros(n, np.bool_)
  sx, sy, count = np.zeros(n), np.zeros(n), np.zeros(n)
  for _ in range(c.collision_passes):
    sx[:], sy[:], count[:] = 0.0, 0.0, 0.0
    overlap = False
    for a in range(n):
      ra = c.ball_radius if a == 0 else c.player_radius
      for b in range(max(a + 1, 1), n):
        reach = ra + c.player_radius
        dx, dy = x[b] - x[a], y[b] - y[a]
        if dx * dx + dy * dy >= reach * reach:
          continue
        overlap = True
        collided[a], collided[b] = True, True
        ax, ay, bx, by = _split(x[a], y[a], x[b], y[b], reach, c)
        sx[a] += ax
        sy[a] += ay
        sx[b] += bx
        sy[b] += by
        count[a] += 1.0
        count[b] += 1.0
    if not overlap:
      break
    for k in range(n):
      if count[k] > 0.0:
        x[k], y[k] = sx[k] / count[k], sy[k] / count[k]
  hits = 0
  for k in range(n):
    if collided[k]:
      hits += 1
      qpos[xy_qpos[k, 0]], qpos[xy_qpos[k, 1]] = x[k], y[k]
      qvel[xy_dof[k, 0]] *= c.collision_bounce
      qvel[xy_dof[k, 1]] *= c.collision_bounce
  return hits
