"""JVRC-1 model: posture, frames, Jacobians against finite differences, error messages."""

import numpy as np
import pinocchio as pin
import pytest

from locoman.errors import FrameNotFound, JointNotFound, UnknownChoice
from locoman.robots import Robot


@pytest.fixture(scope="module")
def robot() -> Robot:
    return Robot()


def test_reduced_model_locks_the_fingers(robot):
    assert robot.nv == 6 + 32
    assert robot.nq == 7 + 32
    assert not any("THUMB" in n or "INDEX" in n or "LITTLE" in n for n in robot.joint_names)
    assert robot.joint_names[0] == "root_joint"
    assert robot.mass == pytest.approx(62.4, abs=1e-6)


def test_half_sitting_soles_flat_on_the_ground_and_centred(robot):
    q = robot.half_sitting()
    mids = []
    for side in ("left", "right"):
        M = robot.frame_placement(robot.sole_frame(side), q)
        assert abs(M.translation[2]) < 1e-9
        np.testing.assert_allclose(M.rotation, np.eye(3), atol=1e-9)
        mids.append(M.translation)
    np.testing.assert_allclose((mids[0] + mids[1]) / 2, 0.0, atol=1e-9)
    assert mids[0][1] - mids[1][1] == pytest.approx(0.192, abs=1e-6)
    assert np.all(q[7:] >= robot.lower_limits) and np.all(q[7:] <= robot.upper_limits)


def test_half_sitting_com_projects_between_the_feet(robot):
    q = robot.half_sitting()
    com = robot.com(q)
    half_length = robot.description.sole.length / 2
    assert abs(com[0]) < half_length - 0.05  # well inside the soles' front-back extent
    assert abs(com[1]) < 1e-9
    assert 0.7 < com[2] < 1.0


def test_sole_frame_sits_at_the_measured_foot_geometry(robot):
    """The sole centre is 0.108 m below the ankle pitch joint, 0.031 m ahead of it."""
    q = robot.half_sitting()
    for side, ankle in (("left", "L_ANKLE_P_S"), ("right", "R_ANKLE_P_S")):
        M_ankle = robot.frame_placement(ankle, q)
        M_sole = robot.frame_placement(robot.sole_frame(side), q)
        local = M_ankle.actInv(M_sole).translation
        np.testing.assert_allclose(local, [0.031, 0.0, -0.108], atol=1e-12)


def test_cameras_look_forward_and_down(robot):
    q = robot.half_sitting()
    axis = robot.frame_placement("gaze", q).rotation[:, 2]
    # optical axis 30 deg below the head's x axis, the torso pitched forward by WAIST_P
    down = np.pi / 6 + robot.description.half_sitting["WAIST_P"]
    np.testing.assert_allclose(axis, [np.cos(down), 0.0, -np.sin(down)], atol=1e-4)
    left = robot.frame_placement("left_camera", q).translation
    right = robot.frame_placement("right_camera", q).translation
    assert np.linalg.norm(left - right) == pytest.approx(robot.description.camera_baseline)


def _random_q(robot, rng):
    q = robot.half_sitting()
    q[7:] = rng.uniform(robot.lower_limits, robot.upper_limits)
    v = rng.standard_normal(robot.nv) * 0.3
    return robot.integrate(q, np.concatenate([v[:6], np.zeros(robot.nv - 6)]))


@pytest.mark.parametrize("frame", ["left_sole", "right_palm", "gaze", "left_camera"])
def test_frame_jacobian_matches_finite_differences(robot, frame):
    rng = np.random.default_rng(3)
    for _ in range(3):
        q = _random_q(robot, rng)
        J = robot.frame_jacobian(frame, q)
        M0 = robot.frame_placement(frame, q)
        eps = 1e-6
        Jfd = np.zeros_like(J)
        for i in range(robot.nv):
            dv = np.zeros(robot.nv)
            dv[i] = eps
            M1 = robot.frame_placement(frame, robot.integrate(q, dv))
            Jfd[:3, i] = (M1.translation - M0.translation) / eps
            Jfd[3:, i] = pin.log3(M1.rotation @ M0.rotation.T) / eps
        np.testing.assert_allclose(J, Jfd, atol=2e-5)


def test_com_jacobian_matches_finite_differences(robot):
    rng = np.random.default_rng(4)
    q = _random_q(robot, rng)
    J = robot.com_jacobian(q)
    c0 = robot.com(q)
    eps = 1e-6
    Jfd = np.column_stack(
        [
            (robot.com(robot.integrate(q, eps * np.eye(robot.nv)[i])) - c0) / eps
            for i in range(robot.nv)
        ]
    )
    np.testing.assert_allclose(J, Jfd, atol=2e-6)


def test_unknown_frame_lists_the_valid_names(robot):
    with pytest.raises(FrameNotFound) as info:
        robot.frame_id("left_hand")
    message = str(info.value)
    assert message.startswith(
        "unknown frame 'left_hand'; valid: left_sole, left_palm, left_camera, "
    )
    assert "left_palm" in message and "right_sole" in message
    assert "left_palm" in info.value.available


def test_unknown_joint_and_group_and_side(robot):
    with pytest.raises(JointNotFound, match="unknown joint 'KNEE'; valid: "):
        robot.joint_id("KNEE")
    with pytest.raises(JointNotFound, match="unknown joint 'tail'; valid: arms, head, "):
        robot.group_v_indices("tail")
    with pytest.raises(UnknownChoice, match="unknown side 'middle'; valid: left, right"):
        robot.sole_frame("middle")


def test_full_configuration_roundtrip(robot):
    q = robot.half_sitting()
    qf = robot.full_configuration(q)
    full = robot.full_model
    data = full.createData()
    pin.framesForwardKinematics(full, data, qf)
    M = data.oMf[full.getFrameId("R_ANKLE_P_S")]
    np.testing.assert_allclose(M.translation, robot.frame_placement("R_ANKLE_P_S", q).translation)
