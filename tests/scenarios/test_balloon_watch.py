"""The reach keeps its gaze on the balloon (docs/reliability.md class 53): after the walk's end
the cameras go on seeing it, so a late wind change is still measured in the reach."""

from __future__ import annotations

import math

import numpy as np
import pytest

from locoman.perception.camera import pose_rt
from locoman.perception.gaze import camera_poses
from locoman.perception.stereo import rig_pose
from locoman.robots import Robot
from locoman.scenarios import run_scenario
from locoman.scenarios.balloon import MAX_SCENARIO_WIND, WIND_LATEST
from locoman.scenarios.result import RunResult

WALK_END = 5.5  # [s] the derivation case's walk of 4 steps (`catchable.Walker.walk_end`)


@pytest.fixture(scope="module")
def robot() -> Robot:
    return Robot()


def reversal(robot: Robot, change: float, **options) -> RunResult:
    """The derivation's case: let go 1 m ahead, the envelope's strongest wind reversed at
    ``change`` [s]."""
    wind = [(0.0, 0.0, MAX_SCENARIO_WIND), (change, 0.0, -MAX_SCENARIO_WIND)]
    return run_scenario("balloon", robot=robot, target=(1.0, 0.0, 2.5), wind=wind, **options)


def test_the_balloon_stays_in_the_images_after_the_walks_end(robot):
    # Before: the reach took the gaze out 0.2 s after the walk's end (the final posture looks
    # down at the catch point), the balloon left both images at 5.9 s and came back at 8.7 s.
    result = reversal(robot, WIND_LATEST, sim="kinematic")
    assert result.success, result.reason
    assert result.hand_activation is not None
    reach = [u for u in result.perception_updates if WALK_END <= u.estimate.t <= 6.5]
    assert len(reach) >= 10 and all(u.in_view for u in reach)


@pytest.mark.slow
def test_the_latest_reversal_of_the_envelope_is_caught_with_the_cameras_in_mujoco(robot):
    # The envelope's worst case (docs/scenarios/balloon.md "The latest change"): missed by 5.8
    # cm, the balloon last seen at 5.7 s; caught once the reach watches it.
    result = reversal(robot, WIND_LATEST, sim="mujoco", perception="camera")
    assert result.success, result.reason
    seen = [u.estimate.t for u in result.perception_updates if u.estimate.found]
    assert max(seen) > WALK_END + 1.0


def gaze_errors(robot: Robot, result: RunResult, start: float, end: float) -> list[float]:
    """[rad] the true balloon's angle off the stereo rig's optical axis at each perception
    update from ``start`` to ``end`` [s] (the robot's simulated configuration then)."""
    angles = []
    for update in result.perception_updates:
        t = update.estimate.t
        if not start <= t <= end:
            continue
        k = int(np.searchsorted(result.trace.t, t - 1e-9))
        R, c = pose_rt(rig_pose(*camera_poses(robot, result.trace.q[k], robot.model.createData())))
        d = R.T @ (np.asarray(update.estimate.truth) - c)
        angles.append(math.atan2(math.hypot(d[0], d[1]), d[2]))
    return angles


def test_the_gaze_follows_the_falling_balloon_until_the_catch_with_the_cameras(robot):
    # Class 78: the gaze aimed at the latest estimate, held between the 10 Hz updates and
    # closing at `gain * error` alone, lagged the balloon falling 0.5 m from the cameras by
    # 7 deg (its rate over the gain); its disc (15 deg) was cut by the images' edge and the
    # detector lost it at 6.9 s, 3.3 s before the catch. Led with the filter's velocity, the
    # gaze stays on it to the catch.
    result = reversal(robot, WIND_LATEST, sim="kinematic", perception="camera")
    assert result.success, result.reason
    catch = result.measured["catch_time"]
    seen = [u.estimate.t for u in result.perception_updates if u.estimate.found]
    assert max(seen) >= catch - 0.15  # found at the last update or the one before
    led = WALK_END + 1.5  # the feedforward blended in (the controller's 1 s ramp), 1 / gain
    errors = gaze_errors(robot, result, led, catch)
    assert len(errors) >= 25 and max(errors) < math.radians(1.0), math.degrees(max(errors))
