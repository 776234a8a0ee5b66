"""The keepaway `Physics`: the server's cycle on MuJoCo, with accessors in server units.

Objects are indexed ball first, then keepers, then takers, so object i + 1 is
player i.  Positions are metres, velocities m/cycle (the server's stored velocity,
after the decay, as sense_body reports it), headings and necks radians.
"""

import logging
import re

import mujoco
import numpy as np
from dm_control.mujoco import engine
from dm_control.rl import control
from numba import njit

from keepaway_mj import constants, params
from keepaway_mj.tasks import actuation

_PLAYER = re.compile(r"(keeper|taker)_\d+$")


@njit(cache=True)
def _read_state(qpos, qvel, xy_qpos, xy_dof, heading_qpos, neck_qpos, decay, cycle_s, pos, vel,
                heading, neck):
  """Copies positions, stored velocities (m/cycle), headings and necks out of MuJoCo's arrays."""
  for i in range(xy_qpos.shape[0]):
    for k in range(2):
      pos[i, k] = qpos[xy_qpos[i, k]]
      vel[i, k] = qvel[xy_dof[i, k]] * cycle_s * decay[i]
  for i in range(heading_qpos.shape[0]):
    heading[i] = qpos[heading_qpos[i]]
    neck[i] = qpos[neck_qpos[i]]


@njit(cache=True)
def _warned(warnings):
  """Whether any of MuJoCo's warning counters is set (a third of `ndarray.any`'s cost)."""
  for i in range(warnings.shape[0]):
    if warnings[i]:
      return True
  return False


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
    self._xy_qpos = model.jnt_qposadr[np.array(xy)]
    self._xy_dof = model.jnt_dofadr[np.array(xy)]
    self._heading_qpos = model.jnt_qposadr[np.array([joint(f"{p}_heading")
                                                     for p in self.player_names])]
    self._neck_qpos = model.jnt_qposadr[np.array([joint(f"{p}_neck") for p in self.player_names])]
    self._mj_model, self._mj_data = model, self.data.ptr
    # Views of MjData's buffers, which live as long as the data: no lookup per cycle.
    self._qpos, self._qvel = self._mj_data.qpos, self._mj_data.qvel
    self._state = (np.zeros((self.players + 1, 2)), np.zeros((self.players + 1, 2)),
                   np.zeros(self.players), np.zeros(self.players))
    self._cycle_s = params.TIMING.cycle_s
    # qvel holds the velocity before the decay; the server reports it after.
    self._decay = np.array([params.BALL.decay] + [params.PLAYER.decay] * self.players)
    self.constants = constants.make(self._region(model))
    self.collisions = 0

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

    Like dm_control's, it raises PhysicsError once MuJoCo has warned (warnings count
    from the last reset), but with one array test instead of three.
    """
    model, data = self._mj_model, self._mj_data
    for _ in range(nstep):
      mujoco.mj_step(model, data)
      self.collisions = actuation.collide(self._qpos, self._qvel, self._xy_qpos, self._xy_dof,
                                          self.constants)
    if _warned(self._warnings):
      names = [w for w, n in zip(mujoco.mjtWarning.__members__, self._warnings) if n]
      message = f"MuJoCo warned: {', '.join(names)}"
      if self._warnings_cause_exception:
        raise control.PhysicsError(message)
      logging.warning(message)

  def state(self):
    """(positions, velocities, headings, necks) as `positions()` etc. give them, in buffers
    reused by the next call: the per-cycle path reads the state once, cheaply."""
    _read_state(self._qpos, self._qvel, self._xy_qpos, self._xy_dof, self._heading_qpos,
                self._neck_qpos, self._decay, self._cycle_s, *self._state)
    return self._state

  def positions(self) -> np.ndarray:
    """(1 + players, 2) world positions: the ball, then each player."""
    return self._mj_data.qpos[self._xy_qpos]

  def velocities(self) -> np.ndarray:
    """(1 + players, 2) stored velocities in m/cycle, after the decay, as sense_body reports."""
    # The same product, in the same order, as `_read_state`: the two agree to the bit.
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
    actuation.apply_commands(command, power, direction, neck, self._qpos, self._qvel,
                             self._xy_qpos, self._xy_dof, self._heading_qpos, self._neck_qpos,
                             noise, self.constants)
