"""The keepaway `Physics`: fast accessors in server units over cached indices.

Objects are indexed ball first, then keepers, then takers, so object i + 1 is
player i.  Positions are metres, velocities m/cycle, headings radians.
"""

import logging

import mujoco
import numpy as np
from dm_control.mujoco import engine
from dm_control.rl import control
from numba import njit

from keepaway_mj import params
from keepaway_mj.tasks import actuation


@njit(cache=True)
def _read_state(qpos, qvel, xy_qpos, xy_dof, heading_qpos, cycle_s, pos, vel, heading):
  """Copies positions, velocities (m/cycle) and headings out of MuJoCo's arrays."""
  for i in range(xy_qpos.shape[0]):
    for k in range(2):
      pos[i, k] = qpos[xy_qpos[i, k]]
      vel[i, k] = qvel[xy_dof[i, k]] * cycle_s
  for i in range(heading_qpos.shape[0]):
    heading[i] = qpos[heading_qpos[i]]


class Physics(engine.Physics):
  """MuJoCo physics for the keepaway field, with index arrays cached once."""

  def _reload_from_data(self, data):
    super()._reload_from_data(data)
    model = self.model.ptr
    names = [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, b) for b in range(model.nbody)]
    self.keepers = sum(n.startswith("keeper_") for n in names)
    self.takers = sum(n.startswith("taker_") for n in names)
    self.player_names = tuple([f"keeper_{i}" for i in range(self.keepers)]
                              + [f"taker_{j}" for j in range(self.takers)])

    def joint(name):
      return mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name)

    xy = [(joint("ball_x"), joint("ball_y"))]
    xy += [(joint(f"{p}_x"), joint(f"{p}_y")) for p in self.player_names]
    heading = [joint(f"{p}_heading") for p in self.player_names]
    self._xy_qpos = model.jnt_qposadr[np.array(xy)]
    self._xy_dof = model.jnt_dofadr[np.array(xy)]
    self._heading_qpos = model.jnt_qposadr[np.array(heading)]
    self._heading_dof = model.jnt_dofadr[np.array(heading)]
    self._mj_model, self._mj_data = model, self.data.ptr
    self._state = (np.zeros((self.players + 1, 2)), np.zeros((self.players + 1, 2)),
                   np.zeros(self.players))
    # Velocities are stored in m/s; the server speaks m/cycle.
    self._cycle_s = params.TIMING.cycle_s

  @property
  def players(self) -> int:
    """Number of players, keepers first."""
    return self.keepers + self.takers

  def step(self, nstep: int = 1) -> None:
    """Advances `nstep` substeps in one `mj_step` call.

    Like dm_control's, it raises PhysicsError once MuJoCo has warned (warnings count
    from the last reset), but with one array test instead of three.
    """
    mujoco.mj_step(self._mj_model, self._mj_data, nstep)
    if self._warnings.any():
      names = [w for w, n in zip(mujoco.mjtWarning.__members__, self._warnings) if n]
      message = f"MuJoCo warned: {', '.join(names)}"
      if self._warnings_cause_exception:
        raise control.PhysicsError(message)
      logging.warning(message)

  def state(self):
    """(positions, velocities, headings) as `positions()` etc. give them, in buffers
    reused by the next call: the per-cycle path reads the state once, cheaply."""
    d = self._mj_data
    _read_state(d.qpos, d.qvel, self._xy_qpos, self._xy_dof, self._heading_qpos, self._cycle_s,
                *self._state)
    return self._state

  def positions(self) -> np.ndarray:
    """(1 + players, 2) world positions: the ball, then each player."""
    return self._mj_data.qpos[self._xy_qpos]

  def velocities(self) -> np.ndarray:
    """(1 + players, 2) velocities in m/cycle."""
    return self._mj_data.qvel[self._xy_dof] * self._cycle_s

  def headings(self) -> np.ndarray:
    """(players,) body headings in radians, in [-pi, pi)."""
    return self._mj_data.qpos[self._heading_qpos]

  def set_positions(self, xy: np.ndarray) -> None:
    self._mj_data.qpos[self._xy_qpos] = xy

  def set_velocities(self, v: np.ndarray) -> None:
    """Sets velocities given in m/cycle."""
    self._mj_data.qvel[self._xy_dof] = v / self._cycle_s

  def set_headings(self, h: np.ndarray) -> None:
    # Headings are set kinematically, as the server turns a player in one go, and
    # kept wrapped (the command kernel wraps too) so reading them costs nothing.
    self._mj_data.qpos[self._heading_qpos] = (np.asarray(h) + np.pi) % (2 * np.pi) - np.pi
    self._mj_data.qvel[self._heading_dof] = 0.0

  def set_dash_forces(self, force: np.ndarray) -> None:
    """Applies (players, 2) forces in newtons for the coming cycle."""
    self._mj_data.qfrc_applied[self._xy_dof[1:]] = force

  def apply_commands(self, action: np.ndarray, noise: np.ndarray) -> None:
    """Applies one cycle's (players, 5) commands; `noise` is (1 + players, 2) uniforms or empty."""
    d = self._mj_data
    actuation.apply_commands(action, d.qpos, d.qvel, d.qfrc_applied, self._xy_qpos,
                             self._xy_dof, self._heading_qpos, self._heading_dof, noise,
                             actuation.CONSTANTS)
