"""Acceptance of the kinematic ball run (ball centre (2.0, 0.0, 0.10), radius 0.10 m)."""

import itertools

import numpy as np
import pytest

from locoman.robots import Robot
from locoman.scenarios import RunResult

HAND_TOLERANCE = 0.01  # [m]
SLIDE_TOLERANCE = 0.001  # [m]
COM_TOLERANCE = 0.005  # [m]


def stance_slides(result: RunResult, side: str) -> float:
    """Largest displacement of the ``side`` sole from where it was when its support began [m]."""
    trace = result.trace
    sole = trace.left_sole if side == "left" else trace.right_sole
    support = np.array([s in ("double", side) for s in trace.support])
    worst, start = 0.0, None
    for i, in_support in enumerate(support):
        if not in_support:
            start = None
            continue
        start = i if start is None else start
        worst = max(worst, float(np.linalg.norm(sole[i] - sole[start])))
    return worst


def test_the_run_succeeds_and_the_hand_ends_on_the_grasp_point(ball_run):
    assert ball_run.success, ball_run.reason
    assert not ball_run.fell and ball_run.reason == ""
    assert ball_run.task_error < HAND_TOLERANCE
    np.testing.assert_allclose(ball_run.grasp_point, [2.0, 0.0, 0.2])  # the top of the ball
    assert ball_run.grasped
    assert len(ball_run.footsteps_executed) >= 4  # it walked


@pytest.mark.parametrize("side", ["left", "right"])
def test_stance_feet_never_slide(ball_run, side):
    assert stance_slides(ball_run, side) < SLIDE_TOLERANCE


def test_the_whole_body_com_follows_the_reference(ball_run):
    trace = ball_run.trace
    error = np.linalg.norm(trace.com - trace.com_ref, axis=1)
    assert error.max() < COM_TOLERANCE
    walking = np.array([s != "double" for s in trace.support])
    assert walking.any() and np.ptp(trace.com[:, 0]) > 1.0  # the CoM travelled


def test_the_multibody_zmp_stays_in_the_support_polygon(ball_run):
    margin = ball_run.trace.zmp_margin
    assert np.all(np.isfinite(margin))
    assert margin.min() > 0.0
    # it is the multibody ZMP, not the reference: they differ by centimetres while walking
    deviation = np.linalg.norm(ball_run.trace.zmp - ball_run.trace.zmp_ref, axis=1)
    assert 0.005 < deviation.max() < 0.1


def test_joint_limits_hold_throughout(ball_run):
    assert ball_run.trace.joint_margin.min() >= 0.0


def test_the_hand_task_enters_only_below_the_posture_threshold(ball_run):
    trace, activation = ball_run.trace, ball_run.hand_activation
    assert activation is not None
    first = int(np.argmax(trace.hand_active))
    assert trace.hand_active[first] and not trace.hand_active[:first].any()
    assert trace.hand_active[first:].all()  # latched
    assert trace.t[first] == pytest.approx(activation.time)
    assert activation.posture_error < 0.05  # ControlSettings().posture_threshold
    assert trace.posture_error[first] == pytest.approx(activation.posture_error)
    assert trace.posture_error[first - 1] >= 0.05 or np.isinf(trace.hand_error[first - 1])
    assert trace.posture_error[:first].max() > 0.5  # it did have to converge first
    assert trace.hand_error[first] > trace.hand_error[-1]  # then the hand closed in


def test_the_json_of_design_section_11(ball_run):
    data = ball_run.to_dict()
    for key in (
        "scenario", "sim", "perception", "replan", "success", "fell", "task_error",
        "sim_time", "wall_time", "footsteps_executed", "replans", "trace",
    ):  # fmt: skip
        assert key in data
    assert (data["scenario"], data["sim"], data["perception"], data["replan"]) == (
        "ball", "kinematic", "ideal", "full",
    )  # fmt: skip
    trace = data["trace"]
    n = len(trace["t"])
    assert n > 1000
    for key in ("t", "com", "zmp_ref", "zmp", "base_z", "support"):
        assert len(trace[key]) == n
    assert set(trace["support"]) == {"left", "right", "double"}
    assert data["replans"][0]["reason"] == "initial" and data["replans"][0]["t"] == 0.0
    feet = data["footsteps_executed"]
    assert [f["side"] for f in feet[:2]] in (["left", "right"], ["right", "left"])
    robot = Robot()
    q0 = robot.half_sitting()
    for f in feet[:2]:  # the two feet at start
        p = robot.frame_placement(robot.sole_frame(f["side"]), q0).translation
        assert (f["x"], f["y"]) == pytest.approx((p[0], p[1]), abs=1e-6)
    sides = [f["side"] for f in feet[1:]]
    assert all(a != b for a, b in itertools.pairwise(sides))  # feet alternate
    assert data["sim_time"] == pytest.approx(trace["t"][-1] + 0.005)
    assert ball_run.real_time_factor > 0


def test_the_observer_sees_every_period_and_every_landing(observed_ball_run):
    result, ticks = observed_ball_run
    np.testing.assert_array_equal(ticks.t, result.trace.t)  # one tick per recorded period
    assert ticks.landed == list(range(len(result.footsteps_executed) - 2))
