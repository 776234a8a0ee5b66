"""The keepaway `Physics`: the server's cycle on MuJoCo, with accessors in server units.

Objects are indexed ball first, then keepers, then takers, so object i + 1 is
player i.  Positions are metres, velocities m/cycle (the server's stored velocity,
after the decay, as sense_body reports it), headings and necks radians.
"""

import functools
import logging
import re

import mujoco
import numpy as np
from dm_control.mujoco import engine
from dm_control.rl import control

from keepaway_mj import constants, params
from keepaway_mj.kernels import kernel
from keepaway_mj.tasks import actuation

_PLAYER = re.compile(r"(keeper|taker)_\d+$")


@functools.cache
def layout_dtype(objects: int, players: int) -> np.dtype:
  """One record of MuJoCo's index arrays and the state buffers.

  A kernel takes it as one argument: numba unboxes a record in about 0.3 µs, and each
  array argument costs about 65 ns, every cycle.  One dtype object per size, as numba
  knows a record dtype by identity (see `constants._dtype`).
  """
  return np.dtype([
      ("xy_qpos", np.int64, (objects, 2)), ("xy_dof", np.int64, (objects, 2)),
      ("heading_qpos", np.int64, (players,)), ("neck_qpos", np.int64, (players,)),
      ("decay", np.float64, (objects,)),
      ("pos", np.float64, (objects, 2)), ("vel", np.float64, (objects, 2)),
      ("heading", np.float64, (players,)), ("neck", np.float64, (players,))])


@kernel
def _read(qpos, qvel, s, cycle_s):
  """Copies positions, stored velocities (m/cycle), headings and necks into record `s`."""
  for i in range(s.xy_qpos.shape[0]):
    for k in range(2):
      s.pos[i, k] = qpos[s.xy_qpos[i, k]]
      s.vel[i, k] = qvel[s.xy_dof[i, k]] * cycle_s * s.decay[i]
  for i in range(s.heading_qpos.shape[0]):
    s.heading[i] = qpos[s.heading_qpos[i]]
    s.neck[i] = qpos[s.neck_qpos[i]]


@kernel
def _read_state(qpos, qvel, layout, cycle_s):
  """`_read` into the layout's record."""
  _read(qpos, qvel, layout[0], cycle_s)


@kernel
def _collide(qpos, qvel, layout, bundle, warnings):
  """The server's collisions after a step, then the state read out; returns (objects that
  collided, whether any of MuJoCo's warning counters is set)."""
  s = layout[0]
  hits = actuation.collide(qpos, qvel, s.xy_qpos, s.xy_dof, bundle)
  _read(qpos, qvel, s, bundle[0].cycle_s)
  for i in range(warnings.shape[0]):
    if warnings[i]:
      return hits, True
  return hits, False


@kernel
def _apply_commands(command, power, direction, neck, qpos, qvel, layout, noise, bundle, kicks):
  """`actuation.apply_commands` with the layout's index arrays."""
  s = layout[0]
  actuation.apply_commands(command, power, direction, neck, qpos, qvel, s.xy_qpos, s.xy_dof,
                           s.heading_qpos, s.neck_qpos, noise, bundle, kicks)


class Physics(engine.Physics):
  """MuJoCo physics for the keepaway field, with index arrays cached once."""

  def _reload_from_data(self, data):
    super()._reload_from_data(data)
    model = self.model.ptr
    names = [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, b) for b in range(model.nbody)]
    players = [n for n in names if n and _PLAYER.match(n)]
    self.keepers = sum(n.startswith("keeper_") for n in players)
    self.takers = len(players) - self.keepers
    self.player_names = tuple([f"keeper_{i}" for i in range(self.keepers)]
                              + [f"taker_{j}" for j in range(self.takers)])

    def joint(name):
      return mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name)

    xy = [(joint("ball_x"), joint("ball_y"))]
    xy += [(joint(f"{p}_x"), joint(f"{p}_y")) for p in self.player_names]
    self.layout = np.zeros(1, layout_dtype(self.players + 1, self.players))
    s = self.layout[0]
    s["xy_qpos"] = model.jnt_qposadr[np.array(xy)]
    s["xy_dof"] = model.jnt_dofadr[np.array(xy)]
    s["heading_qpos"] = model.jnt_qposadr[[joint(f"{p}_heading") for p in self.player_names]]
    s["neck_qpos"] = model.jnt_qposadr[[joint(f"{p}_neck") for p in self.player_names]]
    # qvel holds the velocity before the decay; the server reports it after.
    s["decay"] = [params.BALL.decay] + [params.PLAYER.decay] * self.players
    self._xy_qpos, self._xy_dof = s["xy_qpos"], s["xy_dof"]
    self._heading_qpos, self._neck_qpos = s["heading_qpos"], s["neck_qpos"]
    self._decay = s["decay"]
    self.state_buffers = (s["pos"], s["vel"], s["heading"], s["neck"])
    self._mj_model, self._mj_data = model, self.data.ptr
    # Views of MjData's buffers, which live as long as the data: no lookup per cycle.
    self._qpos, self._qvel = self._mj_data.qpos, self._mj_data.qvel
    self._cycle_s = params.TIMING.cycle_s
    self.constants = constants.make(self._region(model))
    self.collisions = 0
    self.kicks = np.zeros(len(self._heading_qpos))   # sense_body's kick counts; the task zeroes them

  @staticmethod
  def _region(model) -> float:
    line = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, "line_east")
    return 2.0 * float(model.geom_pos[line, 0]) if line >= 0 else params.COACH.region

  @property
  def players(self) -> int:
    """Number of players, keepers first."""
    return self.keepers + self.takers

  def step(self, nstep: int = 1) -> None:
    """One server cycle per `nstep`: one Euler `mj_step`, then the server's collisions.

    It leaves the state in `state_buffers`, as `state()` reads it.  Like dm_control's,
    it raises PhysicsError once MuJoCo has warned (warnings count from the last reset),
    but tested in the collisions' kernel.
    """
    model, data, warned = self._mj_model, self._mj_data, False
    for _ in range(nstep):
      mujoco.mj_step(model, data)
      self.collisions, warned = _collide(self._qpos, self._qvel, self.layout, self.constants,
                                         self._warnings)
    if warned:
      names = [w for w, n in zip(mujoco.mjtWarning.__members__, self._warnings) if n]
      message = f"MuJoCo warned: {', '.join(names)}"
      if self._warnings_cause_exception:
        raise control.PhysicsError(message)
      logging.warning(message)

  def after_reset(self):
    """dm_control's forward pass after a reset, checked for warnings, without disabling
    actuation: the model has no actuators, and the context managers cost more than the pass."""
    self.forward()

  def state(self):
    """(positions, velocities, headings, necks) as `positions()` etc. give them, read into
    `state_buffers`, which the next call or step overwrites: the per-cycle path reads the
    state once, cheaply."""
    _read_state(self._qpos, self._qvel, self.layout, self._cycle_s)
    return self.state_buffers

  def positions(self) -> np.ndarray:
    """(1 + players, 2) world positions: the ball, then each player."""
    return self._mj_data.qpos[self._xy_qpos]

  def velocities(self) -> np.ndarray:
    """(1 + players, 2) stored velocities in m/cycle, after the decay, as sense_body reports."""
    # The same product, in the same order, as `_read`: the two agree to the bit.
    return self._mj_data.qvel[self._xy_dof] * self._cycle_s * self._decay[:, None]

  def headings(self) -> np.ndarray:
    """(players,) body headings in radians, in [-pi, pi)."""
    return self._mj_data.qpos[self._heading_qpos]

  def necks(self) -> np.ndarray:
    """(players,) neck angles relative to the body, radians, within ±90°."""
    return self._mj_data.qpos[self._neck_qpos]

  def set_positions(self, xy: np.ndarray) -> None:
    self._mj_data.qpos[self._xy_qpos] = xy

  def set_velocities(self, v: np.ndarray) -> None:
    """Sets stored velocities given in m/cycle (after the decay)."""
    self._mj_data.qvel[self._xy_dof] = np.asarray(v) / (self._cycle_s * self._decay[:, None])

  def set_headings(self, h: np.ndarray) -> None:
    # Kept wrapped (the command kernel wraps too), so reading them costs nothing.
    self._mj_data.qpos[self._heading_qpos] = (np.asarray(h) + np.pi) % (2 * np.pi) - np.pi

  def set_necks(self, neck: np.ndarray) -> None:
    limit = self.constants["neck_max"][0]
    self._mj_data.qpos[self._neck_qpos] = np.clip(neck, -limit, limit)

  def apply_commands(self, command, power, direction, neck, noise) -> None:
    """Applies one cycle's checked commands (see `actuation.apply_commands`)."""
    _apply_commands(command, power, direction, neck, self._qpos, self._qvel, self.layout, noise,
                    self.constants, self.kicks)
