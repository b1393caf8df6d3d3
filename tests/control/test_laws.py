"""The two resolution laws: exponential convergence, strict priorities, agreement, limits."""

import numpy as np
import pytest

from locoman.control import (
    HqpLaw,
    ProjectedLaw,
    StackLevel,
    StackTask,
    robot_state,
    upper_body_rows,
)
from locoman.errors import InvalidProblem
from locoman.hqp import Level, solve
from locoman.tasks import GazeTask, HandTask, PostureTask

DT = 0.005


def rows(levels, robot, q):
    state = robot_state(robot, q)
    return [level.rows(state, np.zeros(robot.nv)) for level in levels]


def run(levels, law, robot, q, ticks):
    """Integrate the stack for ``ticks`` periods; the error norms of the first task per tick."""
    errors = []
    for _ in range(ticks):
        v = law.solve(rows(levels, robot, q), q)
        errors.append(np.linalg.norm(levels[0].tasks[0].error))
        q = robot.integrate(q, v * DT)
    return q, np.array(errors)


def test_a_posture_task_alone_decays_at_its_gain(robot):
    reference = robot.half_sitting()
    reference[7:] += 0.1
    level = StackLevel("posture", [StackTask(PostureTask(robot, reference=reference), gain=4.0)])
    _, e = run([level], ProjectedLaw(damping=1e-6), robot, robot.half_sitting(), 100)
    np.testing.assert_allclose(e[1:] / e[:-1], 1.0 - 4.0 * DT, rtol=1e-6)


def test_a_hand_task_alone_decays_at_its_gain(robot):
    q0 = robot.half_sitting()
    target = robot.frame_placement("right_palm", q0).translation + np.array([0.05, -0.03, 0.04])
    level = StackLevel("hand", [StackTask(HandTask(robot, "right", target=target), gain=5.0)])
    _, e = run([level], ProjectedLaw(damping=1e-6), robot, q0, 300)
    rates = np.log(e[1:] / e[:-1]) / DT
    np.testing.assert_allclose(rates[10:], np.log(1.0 - 5.0 * DT) / DT, rtol=2e-3)
    assert e[-1] < 1e-3 * e[0]


def stack(robot, q):
    """Hand (3), then gaze (2), then the upper-body posture toward another posture (20)."""
    palm = robot.frame_placement("right_palm", q).translation
    hand = HandTask(robot, "right", target=palm + np.array([0.03, 0.02, -0.02]))
    gaze = GazeTask(robot, target=np.array([1.5, 0.3, 0.2]))
    other = q.copy()
    other[7:] += 0.05
    posture = PostureTask(robot, reference=other)
    return [
        StackLevel("hand", [StackTask(hand, gain=2.0)]),
        StackLevel("gaze", [StackTask(gaze, gain=2.0)]),
        StackLevel("posture", [StackTask(posture, gain=2.0, rows=upper_body_rows(robot))]),
    ]


def test_a_lower_task_does_not_disturb_a_higher_one(robot):
    q = robot.half_sitting()
    levels = stack(robot, q)
    law = ProjectedLaw(damping=1e-6)
    full = rows(levels, robot, q)
    v_all = law.solve(full, q)
    v_top = law.solve(full[:1], q)
    for v in (v_all, v_top):
        np.testing.assert_allclose(full[0].J @ v, full[0].rate, atol=1e-8)
    np.testing.assert_allclose(full[1].J @ v_all, full[1].rate, atol=1e-8)
    assert np.linalg.norm(v_all - v_top) > 1e-3  # the lower levels did act


@pytest.mark.parametrize("damping", [1e-6, 1e-4])
def test_the_two_laws_agree_when_no_limit_is_active(robot, damping):
    q = robot.half_sitting()
    full = rows(stack(robot, q), robot, q)
    hqp = HqpLaw(robot, dt=DT, damping=0.0, loop_gain=0.0)  # the rates as asked, as projected
    lb, ub = hqp.bounds(q)
    v_hqp = hqp.solve(full, q)
    assert np.all(v_hqp[6:] > lb[6:] + 1e-3) and np.all(v_hqp[6:] < ub[6:] - 1e-3)
    v_projected = ProjectedLaw(damping=damping).solve(full, q)
    np.testing.assert_allclose(v_projected, v_hqp, atol=50 * damping)


def test_joint_limits_hold_under_the_hqp_law_and_not_under_the_projected_one(robot):
    q0 = robot.half_sitting()
    joint = robot.q_index("R_ELBOW_P") - 7
    reference = q0.copy()
    reference[7 + joint] = robot.upper_limits[joint] + 0.3  # beyond the limit (0 rad)
    level = StackLevel("posture", [StackTask(PostureTask(robot, reference=reference), gain=10.0)])
    q_hqp, _ = run([level], HqpLaw(robot, dt=DT), robot, q0, 300)
    q_projected, _ = run([level], ProjectedLaw(), robot, q0, 300)
    assert np.all(q_hqp[7:] <= robot.upper_limits + 1e-12)
    assert np.all(q_hqp[7:] >= robot.lower_limits - 1e-12)
    assert q_hqp[7 + joint] > robot.upper_limits[joint] - 1e-3  # it went as far as allowed
    assert q_projected[7 + joint] > robot.upper_limits[joint] + 0.2


def test_hqp_bounds(robot):
    law = HqpLaw(robot, dt=DT, limit_rate=10.0)
    q = robot.half_sitting()
    q[7] = robot.lower_limits[0] + 0.01
    lb, ub = law.bounds(q)
    assert np.all(np.isinf(lb[:6])) and np.all(np.isinf(ub[:6]))
    assert lb[6] == pytest.approx(-0.1)
    assert np.all(ub[6:] <= robot.model.velocityLimit[6:])


@pytest.mark.parametrize("backend", ["daqp", "cascade"])
def test_the_hqp_law_solves_its_levels_as_the_hqp_does(robot, backend):
    """Limits active (a posture far beyond them): the law's step is `solve` of its levels."""
    q = robot.half_sitting()
    levels = stack(robot, q)
    levels[-1].tasks[0].task.set_target(q + np.r_[np.zeros(7), np.ones(robot.nq - 7)])
    full = rows(levels, robot, q)
    law = HqpLaw(robot, dt=DT, backend=backend, damping=0.0, loop_gain=0.0)  # rates as asked
    lb, ub = law.bounds(q)
    reference = solve(
        [Level.equality(lv.J, lv.rate, name=lv.name) for lv in full], lb, ub, backend=backend
    )
    v = law.solve(full, q)
    np.testing.assert_allclose(v, reference.x, atol=1e-12)
    assert np.any(np.isclose(v[6:], ub[6:]) | np.isclose(v[6:], lb[6:]))  # a limit binds


def test_a_non_finite_row_is_reported_with_its_level(robot):
    q = robot.half_sitting()
    full = rows(stack(robot, q), robot, q)
    full[1].rate[0] = np.nan
    with pytest.raises(InvalidProblem, match=r"^level 1 \('gaze'\), row 0: lower is nan$"):
        HqpLaw(robot, dt=DT).solve(full, q)
