"""The compiled rows (`control/compiled_rows.py`, `control/rows_kernel.py`) reproduce the
tasks' Python rows: the recorded reference rows to 1e-12, the kernel's rotation logarithm
and frame Jacobians Pinocchio's, and a closed-loop walk the Python path's ticks."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from locoman.control.compiled_rows import support_mask
from locoman.control.controller import WholeBodyController
from locoman.control.state import robot_state
from locoman.robots import Robot
from tests.control.configurations import random_q
from tests.control.reference_rows import DATA, arrays


@pytest.fixture(scope="module")
def robot() -> Robot:
    return Robot()


def test_compiled_rows_reproduce_the_recorded_rows_to_1e_12():
    with np.load(DATA) as data:
        saved = {key: data[key] for key in data.files}
    current = arrays(compiled=True)
    assert sorted(current) == sorted(saved)
    for key, reference in saved.items():
        assert current[key].shape == reference.shape, key
        np.testing.assert_allclose(current[key], reference, rtol=0.0, atol=1e-12, err_msg=key)


def _rotations(rng: np.random.Generator) -> list[np.ndarray]:
    """Random rotations, and ones near the identity and near a half turn (the log's
    special branches)."""
    out = [pin.exp3(rng.normal(0.0, 1.0, 3)) for _ in range(50)]
    for angle in (0.0, 1e-9, 1e-6, 1e-4, 2e-4, 1e-2, np.pi - 1e-2, np.pi - 1e-5, np.pi):
        axis = rng.normal(0.0, 1.0, 3)
        out.append(pin.exp3(angle * axis / np.linalg.norm(axis)))
    return out


def test_log3_and_jlog3_are_pinocchios():
    from locoman.control.rows_kernel import jlog3, log3

    for R in _rotations(np.random.default_rng(0)):
        w = np.empty(3)
        theta = log3(R, w)
        np.testing.assert_allclose(w, pin.log3(R), rtol=0.0, atol=1e-12)
        J = np.empty((3, 3))
        jlog3(theta, w, J)
        np.testing.assert_allclose(J, pin.Jlog3(R), rtol=0.0, atol=1e-12)


def test_frame_jacobians_from_the_joint_jacobians_are_pinocchios(robot):
    from locoman.control.rows_kernel import frame_jacobian

    frames = [robot.frame_id(robot.sole_frame("left")), robot.frame_id("gaze")]
    frames += [robot.frame_id(robot.palm_frame("right")), robot.frame_id(robot.joint_names[0])]
    for seed in range(3):
        robot_state(robot, random_q(robot, seed))
        for frame in frames:
            p = np.array(robot.data.oMf[frame].translation)
            J = np.empty((6, robot.nv))
            frame_jacobian(robot.data.J, support_mask(robot, frame), p, J)
            reference = pin.getFrameJacobian(
                robot.model, robot.data, frame, pin.LOCAL_WORLD_ALIGNED
            )
            np.testing.assert_allclose(J, reference, rtol=0.0, atol=1e-12)


class _Recorder:
    """A law that keeps the levels it is given and answers ``law``'s step (or, without a
    law, the step given in ``replay``)."""

    name = "recorder"

    def __init__(self, law=None):
        self.law, self.levels, self.replay = law, [], None

    def solve(self, levels, q):
        self.levels.append([(lv.name, np.array(lv.J), np.array(lv.rate)) for lv in levels])
        return self.law.solve(levels, q) if self.law is not None else self.replay


def test_a_walk_reaching_and_looking_has_the_python_rows_at_every_tick(robot):
    """One closed loop (the compiled controller's), a second controller with the tasks'
    classes given the same configurations and steps: every tick's levels and errors agree
    to round-off (the hand entering on its posture threshold, ramps below 1, the gaze
    capped, the posture reference moved)."""
    from locoman.control.projected import ProjectedLaw
    from locoman.control.standing import standing_configuration
    from locoman.walking import PatternGenerator, walk_footsteps

    left, right = robot.half_sitting_feet()
    zc = robot.description.walking.com_height
    q = standing_configuration(robot, robot.half_sitting(), com=np.array([0.0, 0.0, zc]))
    fast, slow = (WholeBodyController(robot, compiled=c) for c in (True, False))
    assert fast.compiled is not None and slow.compiled is None
    fast.law, slow.law = _Recorder(ProjectedLaw(damping=1e-3)), _Recorder()
    for controller in (fast, slow):
        controller.set_posture(q)
    generator = PatternGenerator(left, right, zc=zc, steps=walk_footsteps(left, right, 2, dx=0.2))
    active = []
    for k in range(400):
        sample = generator.sample()
        for controller in (fast, slow):
            controller.set_gaze_target(sample.com + np.array([1.0, 0.3, 0.2]))
            if k == 20:
                controller.set_hand_target(sample.com + np.array([0.3, -0.2, 0.0]))
            if k == 250:  # a posture moving along a path
                controller.move_posture(q + 0.01, np.full(robot.nv - 6, 0.05))
            controller.track(sample)
        step = fast.step(q)
        slow.law.replay = step.v
        reference = slow.step(q)
        assert step.hand_active == reference.hand_active
        active.append(step.hand_active)
        assert step.errors.keys() == reference.errors.keys()
        for name, value in step.errors.items():
            assert value == pytest.approx(reference.errors[name], rel=1e-12, abs=1e-12), name
        for (name, J, rate), (name_ref, J_ref, rate_ref) in zip(
            fast.law.levels[-1], slow.law.levels[-1], strict=True
        ):
            assert name == name_ref
            np.testing.assert_allclose(J, J_ref, rtol=0.0, atol=1e-12, err_msg=f"{k} {name}")
            np.testing.assert_allclose(rate, rate_ref, rtol=0.0, atol=1e-12, err_msg=f"{k} {name}")
        q = step.q_des
        generator.tick()
    assert not active[0] and active[-1]  # the hand entered during the walk


def test_a_stack_changed_after_construction_takes_the_python_rows(robot):
    """Levels replaced (a test's or a user's stack) are not the kernel's: the tick is then the
    Python rows' tick, bitwise."""
    from locoman.control.stack import StackLevel

    q = robot.half_sitting()
    ticks = []
    for compiled in (True, False):
        controller = WholeBodyController(robot, law="projected", compiled=compiled)
        feet_com, waist, _, posture = controller.levels
        controller.levels = [feet_com, StackLevel("posture", posture.tasks), waist]
        assert controller.compiled is None or not controller.compiled.covers(controller.levels)
        ticks.append(controller.step(q).v)
    np.testing.assert_array_equal(*ticks)
