"""The compiled MuJoCo model against the Pinocchio model: joints, masses, frames, soles,
cameras, servos, collision filtering; build errors; the model cache."""

from __future__ import annotations

import dataclasses
import math
import shutil
from pathlib import Path

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from locoman.errors import InvalidInput, SimulationError
from locoman.robots import Robot, load_description
from locoman.sim import Ball, MujocoSim, ServoGains, SimParams, build_model
from locoman.sim.model_cache import ModelCache
from locoman.sim.robot_model import COLLISION_GROUP, VISUAL_GROUP


def _random_configuration(robot: Robot, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    q = robot.half_sitting()
    q[:3] = rng.uniform(-1, 1, 3)
    q[3:7] = pin.Quaternion(pin.rpy.rpyToMatrix(*rng.uniform(-1, 1, 3))).coeffs()
    q[7:] = rng.uniform(robot.lower_limits, robot.upper_limits)
    return q


def test_joints_and_servos_follow_the_pinocchio_order(robot, standing_sim):
    m = standing_sim.model
    assert [m.joint(i).name for i in range(m.njnt)] == robot.joint_names
    assert [m.actuator(i).name for i in range(m.nu)] == robot.actuated_joint_names
    assert m.jnt_type[0] == mujoco.mjtJoint.mjJNT_FREE
    assert m.nv == robot.nv and m.nq == robot.nq


def test_masses_and_centres_of_mass_match_pinocchio(robot, standing_sim):
    m = standing_sim.model
    assert float(m.body_mass.sum()) == pytest.approx(62.4, abs=1e-9)
    q = _random_configuration(robot, 0)
    standing_sim.reset(q)
    np.testing.assert_allclose(
        standing_sim.data.subtree_com[standing_sim.model.body(standing_sim.names.root).id],
        robot.com(q),
        atol=1e-9,
    )


def test_sites_and_bodies_match_pinocchio_frames_at_any_configuration(robot, standing_sim):
    """Checks the quaternion (x y z w vs w x y z) and joint mappings of `reset`."""
    for seed in range(3):
        q = _random_configuration(robot, seed)
        standing_sim.reset(q)
        np.testing.assert_allclose(standing_sim.q_measured(), q, atol=1e-12)
        for frame in robot.description.frames:
            M = robot.frame_placement(frame, q)
            site = standing_sim.data.site(frame)
            np.testing.assert_allclose(site.xpos, M.translation, atol=1e-9)
            np.testing.assert_allclose(site.xmat.reshape(3, 3), M.rotation, atol=1e-9)


def test_sole_boxes_are_the_sole_rectangles_with_their_bottom_on_the_ground(robot, standing_sim):
    standing_sim.reset()
    q = robot.half_sitting()
    sole = robot.description.sole
    for side in ("left", "right"):
        geom = standing_sim.data.geom(robot.sole_frame(side))
        size = standing_sim.model.geom(robot.sole_frame(side)).size
        np.testing.assert_allclose(size[:2], [sole.length / 2, sole.width / 2], atol=1e-12)
        R, c = geom.xmat.reshape(3, 3), geom.xpos
        bottom = [
            c + R @ [sx * size[0], sy * size[1], -size[2]] for sx in (-1, 1) for sy in (-1, 1)
        ]
        M = robot.frame_placement(robot.sole_frame(side), q)
        expected = [
            M.act(np.array([sx * sole.length / 2, sy * sole.width / 2, 0.0]))
            for sx in (-1, 1)
            for sy in (-1, 1)
        ]
        np.testing.assert_allclose(bottom, expected, atol=1e-9)
        np.testing.assert_allclose(np.array(bottom)[:, 2], 0.0, atol=1e-9)


def test_only_the_soles_touch_anything_at_half_sitting(robot, standing_sim):
    standing_sim.reset()
    for _ in range(10):
        standing_sim.step(robot.half_sitting())
    d, m = standing_sim.data, standing_sim.model
    geoms = zip(d.contact.geom1[: d.ncon], d.contact.geom2[: d.ncon], strict=True)
    pairs = {(m.geom(g1).name, m.geom(g2).name) for g1, g2 in geoms}
    assert pairs == {("ground", "left_sole"), ("ground", "right_sole")}


def test_visual_meshes_are_converted_and_never_collide(standing_sim):
    m = standing_sim.model
    meshes = [g for g in range(m.ngeom) if m.geom_type[g] == mujoco.mjtGeom.mjGEOM_MESH]
    visuals = [g for g in meshes if m.geom_group[g] == VISUAL_GROUP]
    assert len(visuals) == 35  # every visual of the URDF, fingers included
    faces = sum(int(m.mesh_facenum[m.geom_dataid[g]]) for g in visuals)
    assert faces == 8733  # the DAE files' triangles
    for g in visuals:
        assert m.geom_contype[g] == 0 and m.geom_conaffinity[g] == 0
    hulls = [g for g in meshes if m.geom_group[g] == COLLISION_GROUP]  # one per link but the feet
    assert m.nmesh == len(visuals) + len(hulls)
    assert all(m.geom(g).name.endswith("_collision") for g in hulls)


def test_cameras_sit_at_the_urdf_frames_looking_along_their_optical_axis(robot, standing_sim):
    q = robot.half_sitting()
    standing_sim.reset(q)
    m, d = standing_sim.model, standing_sim.data
    for name in ("left_camera", "right_camera"):
        M = robot.frame_placement(name, q)
        cam = d.camera(name)
        np.testing.assert_allclose(cam.xpos, M.translation, atol=1e-9)
        R = cam.xmat.reshape(3, 3)
        np.testing.assert_allclose(-R[:, 2], M.rotation[:, 2], atol=1e-9)  # MuJoCo looks at -z
        np.testing.assert_allclose(-R[:, 1], M.rotation[:, 1], atol=1e-9)  # OpenCV y is down
        width, height = m.cam_resolution[m.camera(name).id]
        fovy = math.radians(m.cam_fovy[m.camera(name).id])
        hfov = 2 * math.atan(math.tan(fovy / 2) * width / height)
        assert hfov == pytest.approx(robot.description.camera_hfov, abs=1e-9)
        assert (width, height) == (320, 240)
    assert d.camera("left_camera").xpos[1] - d.camera("right_camera").xpos[1] == pytest.approx(
        0.06, abs=1e-9
    )


def test_servo_gains_and_torque_limits_come_from_the_groups(robot, standing_sim):
    m, params = standing_sim.model, standing_sim.params
    for joint, group in (("L_KNEE", "legs"), ("WAIST_P", "torso"), ("R_ELBOW_P", "arms")):
        gains = params.servos[group]
        a = m.actuator(joint)
        assert a.gainprm[0] == gains.kp
        np.testing.assert_allclose(a.biasprm[:3], [0.0, -gains.kp, -gains.kv])
        assert m.dof_armature[m.joint(joint).dofadr[0]] == gains.armature
        limit = robot.model.effortLimit[robot.v_index(joint)] * params.torque_limit_scale
        np.testing.assert_allclose(a.forcerange, [-limit, limit])
    assert m.opt.timestep <= 0.002
    assert m.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    assert m.opt.cone == mujoco.mjtCone.mjCONE_ELLIPTIC


def test_bad_parameters_are_refused_where_they_enter():
    with pytest.raises(InvalidInput, match=r"timestep must be in \(0, 0.002\] s, got 0.005"):
        SimParams(timestep=0.005)
    with pytest.raises(InvalidInput, match="positive multiple of the timestep"):
        SimParams(timestep=0.002, control_period=0.005)
    with pytest.raises(InvalidInput, match="servos needs a 'default' entry; given: legs"):
        SimParams(servos={"legs": ServoGains(kp=1.0, kv=0.0, armature=0.0)})
    with pytest.raises(InvalidInput, match="servo kp must be finite and > 0, got -1"):
        ServoGains(kp=-1.0, kv=0.0, armature=0.0)
    with pytest.raises(InvalidInput, match=r"Ball.radius must be > 0, got -0.1"):
        Ball(radius=-0.1)


def _copied_robot(tmp_path: Path) -> tuple[Robot, Path]:
    """JVRC-1 from a copy of its URDF (the meshes linked), so that the URDF can be edited."""
    original = load_description("jvrc1").resolve_urdf()
    package = tmp_path / "jvrc_description"
    (package / "urdf").mkdir(parents=True)
    (package / "meshes").symlink_to(original.parent.parent / "meshes")
    urdf = package / "urdf" / "jvrc1.urdf"
    shutil.copy(original, urdf)
    description = dataclasses.replace(
        load_description("jvrc1"), urdf_package=None, urdf_path=str(urdf)
    )
    return Robot(description), urdf


def test_unbuildable_models_raise_a_simulation_error(tmp_path, robot, cache_dir):
    copied, urdf = _copied_robot(tmp_path)
    urdf.unlink()
    with pytest.raises(SimulationError, match=r"cannot build the MuJoCo model of 'jvrc1': .*"):
        build_model(copied, cache_dir=tmp_path / "cache")
    with pytest.raises(SimulationError, match="unique names; repeated: ball"):
        MujocoSim(robot, [Ball(), Ball(position=(2, 0, 0.1))], cache_dir=cache_dir)


def test_the_cache_rebuilds_exactly_when_an_input_changes(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # MuJoCo logs the corrupt file's warning to ./MUJOCO_LOG.TXT
    copied, urdf = _copied_robot(tmp_path)
    cache = tmp_path / "cache"
    first = build_model(copied, cache_dir=cache)
    again = build_model(copied, cache_dir=cache)
    assert first.built and not again.built and again.key == first.key
    assert again.model.nbody == first.model.nbody

    other_params = build_model(copied, params=SimParams(timestep=0.0005), cache_dir=cache)
    assert other_params.built and other_params.key != first.key
    other_scene = build_model(copied, [Ball()], cache_dir=cache)
    assert other_scene.built and other_scene.key not in (first.key, other_params.key)

    # a heavier pelvis in the URDF: a new key and a model with the new mass
    text = urdf.read_text()
    pelvis = text.index('<link name="PELVIS_S">')
    urdf.write_text(text[:pelvis] + text[pelvis:].replace('value="10.0"', 'value="10.5"', 1))
    edited = build_model(Robot(copied.description), cache_dir=cache)
    assert edited.built and edited.key != first.key
    assert float(edited.model.body_mass.sum()) == pytest.approx(62.9, abs=1e-9)

    # a corrupt cache file is rebuilt
    ModelCache(cache).path(first.key).write_bytes(b"not a model")
    urdf.write_text(text)
    assert build_model(copied, cache_dir=cache).built
