"""The field model: the shipped XML, its structure, and the K v T builder."""

import mujoco
import numpy as np
import pytest

from keepaway_mj import field, params

FIELD = str(field.FIELD_XML)


def names(model, kind, count):
  return [mujoco.mj_id2name(model, kind, i) for i in range(count)]


def test_shipped_file_loads_with_the_bodies_and_joints():
  model = mujoco.MjModel.from_xml_path("assets/field.xml")
  bodies = names(model, mujoco.mjtObj.mjOBJ_BODY, model.nbody)
  assert bodies == ["world", "ball", "keeper_0", "keeper_1", "keeper_2", "taker_0", "taker_1"]
  slide, hinge = mujoco.mjtJoint.mjJNT_SLIDE, mujoco.mjtJoint.mjJNT_HINGE
  for b in range(2, model.nbody):
    joints = range(model.body_jntadr[b], model.body_jntadr[b] + model.body_jntnum[b])
    assert [int(model.jnt_type[j]) for j in joints] == [int(slide), int(slide), int(hinge)]
    assert [tuple(model.jnt_axis[j]) for j in joints] == [(1, 0, 0), (0, 1, 0), (0, 0, 1)]
  ball = model.body("ball").id
  assert model.body_jntnum[ball] == 2
  assert [int(model.jnt_type[model.body_jntadr[ball] + j]) for j in range(2)] == [int(slide)] * 2
  assert model.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST


def test_collision_geoms_are_spheres_or_capsules_and_nothing_touches_the_floor():
  model = mujoco.MjModel.from_xml_path(FIELD)
  floor = model.geom("floor").id
  colliding = [g for g in range(model.ngeom)
               if model.geom_contype[g] or model.geom_conaffinity[g]]
  assert colliding, "players and the ball must collide with each other"
  for g in colliding:
    assert int(model.geom_type[g]) in (int(mujoco.mjtGeom.mjGEOM_SPHERE),
                                      int(mujoco.mjtGeom.mjGEOM_CAPSULE))
    can_touch_floor = (model.geom_contype[g] & model.geom_conaffinity[floor]
                       or model.geom_contype[floor] & model.geom_conaffinity[g])
    assert not can_touch_floor
  cylinders = [g for g in range(model.ngeom)
               if int(model.geom_type[g]) == int(mujoco.mjtGeom.mjGEOM_CYLINDER)]
  assert len(cylinders) == 5
  assert all(model.geom_contype[g] == 0 and model.geom_conaffinity[g] == 0 for g in cylinders)


def test_team_colours_differ():
  model = mujoco.MjModel.from_xml_path(FIELD)
  keeper = model.mat_rgba[model.geom_matid[model.geom("keeper_0_body").id]]
  taker = model.mat_rgba[model.geom_matid[model.geom("taker_0_body").id]]
  assert not np.allclose(keeper, taker)


def test_shipped_file_matches_the_builder_and_params():
  shipped = mujoco.MjModel.from_xml_path(FIELD)
  built = mujoco.MjModel.from_xml_string(field.build(3, 2, 20.0))
  for attr in ("dof_damping", "body_mass", "geom_size", "geom_pos", "qpos0", "jnt_type",
               "geom_contype", "geom_conaffinity"):
    np.testing.assert_allclose(getattr(shipped, attr), getattr(built, attr), err_msg=attr)
  assert shipped.opt.timestep == params.TIMING.timestep_s
  assert shipped.body("ball").mass[0] == params.BALL.mass
  assert shipped.geom("ball").size[0] == params.BALL.radius
  assert shipped.geom("keeper_0_collision").size[0] == params.PLAYER.radius


def test_qpos_is_the_world_position():
  model = mujoco.MjModel.from_xml_path(FIELD)
  data = mujoco.MjData(model)
  mujoco.mj_forward(model, data)
  for name in ("keeper_0", "taker_1"):
    qx = data.qpos[model.jnt_qposadr[model.joint(f"{name}_x").id]]
    qy = data.qpos[model.jnt_qposadr[model.joint(f"{name}_y").id]]
    np.testing.assert_allclose(data.body(name).xpos[:2], [qx, qy])


@pytest.mark.parametrize("keepers,takers,region", [(2, 1, 15.0), (4, 3, 25.0), (6, 5, 40.0)])
def test_builder_makes_k_vs_t_on_any_region(keepers, takers, region):
  model = mujoco.MjModel.from_xml_string(field.build(keepers, takers, region))
  bodies = names(model, mujoco.mjtObj.mjOBJ_BODY, model.nbody)
  assert bodies == (["world", "ball"] + [f"keeper_{i}" for i in range(keepers)]
                    + [f"taker_{j}" for j in range(takers)])
  assert model.nq == 2 + 3 * (keepers + takers)
  np.testing.assert_allclose(model.geom("line_east").pos[0], region / 2)
  np.testing.assert_allclose(model.geom("line_north").pos[1], region / 2)
  np.testing.assert_allclose(model.geom("line_north").size[0], region / 2 + 0.05)
  # Every player keeps the template's damping, whatever the size.
  np.testing.assert_allclose(model.dof_damping[model.jnt_dofadr[model.joint(f"taker_{takers - 1}_x").id]],
                             params.damping(params.PLAYER))


@pytest.mark.parametrize("kwargs,word", [({"keepers": 1}, "keepers"), ({"takers": 0}, "takers"),
                                         ({"region": -3}, "region"), ({"keepers": 2.5}, "keepers")])
def test_builder_rejects_bad_sizes(kwargs, word):
  with pytest.raises(ValueError, match=word):
    field.build(**kwargs)
