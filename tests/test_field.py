"""The field model: the shipped XML, its structure, and the K v T builder."""

import mujoco
import numpy as np
import pytest

from keepaway_mj import field, params

FIELD = str(field.FIELD_XML)
SLIDE, HINGE = int(mujoco.mjtJoint.mjJNT_SLIDE), int(mujoco.mjtJoint.mjJNT_HINGE)


def names(model, kind, count):
  return [mujoco.mj_id2name(model, kind, i) for i in range(count)]


def test_the_committed_file_is_what_the_builder_writes():
  assert field.FIELD_XML.read_text() == field.build()
  assert field.build() == field.build(3, 2, 20.0)


def test_the_model_steps_once_a_cycle_with_euler_no_eulerdamp_and_no_contacts():
  model = mujoco.MjModel.from_xml_path(FIELD)
  assert model.opt.integrator == mujoco.mjtIntegrator.mjINT_EULER
  assert model.opt.timestep == params.TIMING.cycle_s == 0.1
  assert model.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_EULERDAMP
  assert model.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_CONTACT
  np.testing.assert_array_equal(model.opt.gravity, 0.0)


def test_shipped_file_loads_with_the_bodies_and_joints():
  model = mujoco.MjModel.from_xml_path(FIELD)
  bodies = names(model, mujoco.mjtObj.mjOBJ_BODY, model.nbody)
  players = ["keeper_0", "keeper_1", "keeper_2", "taker_0", "taker_1"]
  expected = ["world", "ball"]
  for p in players:
    expected += [p, f"{p}_head"]
  assert bodies == expected
  for p in players:
    body = model.body(p).id
    joints = range(model.body_jntadr[body], model.body_jntadr[body] + model.body_jntnum[body])
    assert [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, j) for j in joints] == [
        f"{p}_x", f"{p}_y", f"{p}_heading"]
    assert [int(model.jnt_type[j]) for j in joints] == [SLIDE, SLIDE, HINGE]
    assert [tuple(model.jnt_axis[j]) for j in joints] == [(1, 0, 0), (0, 1, 0), (0, 0, 1)]
    head = model.body(f"{p}_head").id
    assert model.body_parentid[head] == body and model.body_jntnum[head] == 1
    neck = model.body_jntadr[head]
    assert mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, neck) == f"{p}_neck"
    assert int(model.jnt_type[neck]) == HINGE and tuple(model.jnt_axis[neck]) == (0, 0, 1)
  ball = model.body("ball").id
  assert model.body_jntnum[ball] == 2
  assert [int(model.jnt_type[model.body_jntadr[ball] + j]) for j in range(2)] == [SLIDE] * 2
  assert model.nq == model.nv == 2 + 4 * 5


def test_damping_makes_one_step_multiply_the_velocity_by_the_decay():
  model = mujoco.MjModel.from_xml_path(FIELD)
  dt = params.TIMING.cycle_s
  for body, name, kind in (("ball", "ball_x", params.BALL), ("keeper_0", "keeper_0_y",
                                                             params.PLAYER)):
    mass = model.body_subtreemass[model.body(body).id]
    assert mass == pytest.approx(kind.mass)
    damping = model.dof_damping[model.jnt_dofadr[model.joint(name).id]]
    assert damping == pytest.approx(mass * (1 - kind.decay) / dt, rel=1e-12)
    assert damping == pytest.approx(params.damping(kind), rel=1e-12)
  for p in ("keeper_0", "taker_1"):
    for j in (f"{p}_heading", f"{p}_neck"):
      assert model.dof_damping[model.jnt_dofadr[model.joint(j).id]] == 0.0
  # One step of free motion: qvel × decay and qpos + Δt·(new qvel).
  data = mujoco.MjData(model)
  data.qvel[:] = np.where(model.dof_damping > 0, 3.0, 0.0)
  q0 = data.qpos.copy()
  mujoco.mj_step(model, data)
  decay = 1 - model.dof_damping * dt / np.array(
      [model.body_subtreemass[model.dof_bodyid[d]] if model.dof_damping[d] else 1.0
       for d in range(model.nv)])
  slides = model.dof_damping > 0
  np.testing.assert_allclose(data.qvel[slides], 3.0 * decay[slides], rtol=1e-12)
  np.testing.assert_allclose(data.qpos - q0, dt * data.qvel, atol=1e-12)
  ball_x = model.jnt_dofadr[model.joint("ball_x").id]
  assert data.qvel[ball_x] == pytest.approx(3.0 * params.BALL.decay, rel=1e-12)


def test_geoms_are_for_display_only():
  model = mujoco.MjModel.from_xml_path(FIELD)
  assert not any(model.geom_contype) and not any(model.geom_conaffinity)
  assert model.geom("ball").size[0] == params.BALL.radius
  assert model.geom("keeper_0_body").size[0] == params.PLAYER.radius


def test_team_colours_differ():
  model = mujoco.MjModel.from_xml_path(FIELD)
  keeper = model.mat_rgba[model.geom_matid[model.geom("keeper_0_body").id]]
  taker = model.mat_rgba[model.geom_matid[model.geom("taker_0_body").id]]
  assert not np.allclose(keeper, taker)


def test_qpos_is_the_world_position():
  model = mujoco.MjModel.from_xml_path(FIELD)
  data = mujoco.MjData(model)
  mujoco.mj_forward(model, data)
  for name in ("keeper_0", "taker_1"):
    qx = data.qpos[model.jnt_qposadr[model.joint(f"{name}_x").id]]
    qy = data.qpos[model.jnt_qposadr[model.joint(f"{name}_y").id]]
    np.testing.assert_allclose(data.body(name).xpos[:2], [qx, qy])


@pytest.mark.parametrize("keepers,takers,region", [(2, 1, 15.0), (4, 3, 25.0), (6, 5, 40.0),
                                                   (11, 11, 8.0)])
def test_builder_makes_k_vs_t_on_any_region(keepers, takers, region):
  model = mujoco.MjModel.from_xml_string(field.build(keepers, takers, region))
  bodies = names(model, mujoco.mjtObj.mjOBJ_BODY, model.nbody)
  players = [f"keeper_{i}" for i in range(keepers)] + [f"taker_{j}" for j in range(takers)]
  expected = ["world", "ball"]
  for p in players:
    expected += [p, f"{p}_head"]
  assert bodies == expected
  assert model.nq == 2 + 4 * (keepers + takers)
  np.testing.assert_allclose(model.geom("line_east").pos[0], region / 2)
  np.testing.assert_allclose(model.geom("line_north").pos[1], region / 2)
  np.testing.assert_allclose(model.geom("line_north").size[0], region / 2 + 0.05)
  np.testing.assert_allclose(
      model.dof_damping[model.jnt_dofadr[model.joint(f"taker_{takers - 1}_x").id]],
      params.damping(params.PLAYER))


@pytest.mark.parametrize("kwargs,word", [({"keepers": 1}, "keepers"), ({"takers": 0}, "takers"),
                                         ({"keepers": 12}, "keepers"), ({"takers": 12}, "takers"),
                                         ({"region": -3}, "region"), ({"keepers": 2.5}, "keepers"),
                                         ({"keepers": True}, "keepers")])
def test_builder_rejects_bad_sizes(kwargs, word):
  with pytest.raises(ValueError, match=word):
    field.build(**kwargs)
