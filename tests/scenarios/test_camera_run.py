"""The ball at 2 m in MuJoCo with camera perception, rolled 0.3 m sideways at 3 s (issue 7's
last acceptance item): the hand ends on it, the gaze keeps it in both images, and the
estimates far from the robot stay within the stereo noise model's reach."""

from __future__ import annotations

import numpy as np
import pytest

from locoman.scenarios import RunResult, run_scenario

MOVE, MOVE_AT, SPEED = (0.0, 0.3), 3.0, 0.5  # [m], [s], [m/s] (ObjectMove's default speed)
FAR = 0.8  # [m]: horizontal distance of the ball from the CoM beyond which the robot's own
# body is out of the way (it hides the ball at arm's length: feet while walking, then the hand)
FAR_ERROR = 0.025  # [m]: 3.3 depth standard deviations of one measurement at 2 m (7.6 mm)
KICK = 2  # updates after the roll starts and after it stops, while the filter restarts


@pytest.fixture(scope="module")
def camera_run() -> RunResult:
    return run_scenario("ball", sim="mujoco", perception="camera", move=MOVE, move_at=MOVE_AT)


@pytest.mark.slow
def test_the_hand_ends_on_the_moved_ball(camera_run):
    assert camera_run.success, camera_run.reason
    assert camera_run.task_error < 0.01
    assert camera_run.grasped
    final = camera_run.perception_updates[-1].estimate.truth
    np.testing.assert_allclose(final[:2], [2.0, 0.3], atol=0.01)  # the ball did roll


@pytest.mark.slow
def test_the_gaze_keeps_the_ball_in_both_images(camera_run):
    assert camera_run.in_view >= 0.95


@pytest.mark.slow
def test_estimates_far_from_the_robot_are_within_the_noise(camera_run):
    trace = camera_run.trace
    stop = MOVE_AT + np.hypot(*MOVE) / SPEED
    period = 0.1
    far, errors = 0, []
    for update in camera_run.perception_updates:
        e = update.estimate
        k = min(int(np.searchsorted(trace.t, e.t)), len(trace.t) - 1)
        if np.linalg.norm(e.truth[:2] - trace.com[k, :2]) < FAR:
            continue
        far += 1
        kicked = any(0 < e.t - t0 < (KICK + 0.5) * period for t0 in (MOVE_AT, stop))
        if e.found and not kicked:
            errors.append(e.error)
            assert e.error < FAR_ERROR, f"t = {e.t:.1f} s: {e.error * 100:.1f} cm off"
    assert far >= 40 and len(errors) >= 0.8 * far  # seen most of the walk
    assert np.median(errors) < 0.01
