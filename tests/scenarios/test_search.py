"""The look's floor search (`floor_search`): balls placed at random on the floor it covers (0.3 m
from the stance midpoint out to the envelope's farthest rolled ball, any bearing, behind the
robot and at its feet) are in both cameras' images, whole, at one of its gaze points, in the
turn's sweep or at one of the points after the turn (the cameras' poses from the robot's
kinematics with the neck turned to each point); the session-8 pattern missed the near ones.
The run of the MuJoCo ball sweep seed 82 run 38 (its ball rolled behind the robot to 0.8 m
of the feet, not found) is found and reached in the kinematic simulator with the cameras."""

from __future__ import annotations

import math

import numpy as np
import pytest

from locoman.errors import InvalidInput
from locoman.perception.camera import CameraModel
from locoman.perception.gaze import camera_poses, gaze_posture
from locoman.robots import Robot
from locoman.robots.robot import load_robot
from locoman.scenarios import RunSettings, run_scenario
from locoman.scenarios.ball import DEFAULT_RADIUS, SEARCH_FLOOR
from locoman.scenarios.phases.search import floor_search
from locoman.scenarios.search_pattern import SearchPattern
from locoman.scenarios.start import ready, turned

RADIUS = DEFAULT_RADIUS


@pytest.fixture(scope="module")
def robot() -> Robot:
    return Robot()


@pytest.fixture(scope="module")
def standing(robot) -> np.ndarray:
    return ready(robot, RunSettings().for_robot(robot).control.zc)


def shown(robot: Robot, q: np.ndarray, gaze: np.ndarray, centres: np.ndarray) -> np.ndarray:
    """(m,) whether both images show each ball (centres (m, 3)) whole, 2 px from the edges,
    the neck turned to the floor point ``gaze`` from ``q`` (`Perception.shows`'s criterion)."""
    camera = CameraModel.from_description(robot.description)
    poses = camera_poses(robot, gaze_posture(robot, gaze, q), robot.model.createData())
    seen = np.ones(len(centres), dtype=bool)
    for pose in poses:
        uv = camera.project(centres, pose)
        distance = np.linalg.norm(centres - pose.translation, axis=1)
        seen &= camera.in_image(uv, margin=camera.fx * RADIUS / distance + 2.0)
    return seen


def floor(point, heading: float) -> np.ndarray:
    """(3,) the floor point (bearing, distance) from a stance at the origin facing ``heading``."""
    bearing, distance = point
    a = heading + bearing
    return np.array([distance * math.cos(a), distance * math.sin(a), 0.0])


def covered(robot: Robot, q: np.ndarray, pattern: SearchPattern, centres: np.ndarray):
    """(m,) whether the search shows each ball: its points, the turn (every 0.02 rad of the
    stance's heading, the gaze on the last point) and its points after the turn."""
    seen = np.zeros(len(centres), dtype=bool)
    for point in pattern.points:
        seen |= shown(robot, q, floor(point, 0.0), centres)
    for heading in np.arange(0.0, pattern.turn + 1e-9, 0.02):
        seen |= shown(robot, turned(q, heading), floor(pattern.points[-1], heading), centres)
    for point in pattern.after:
        seen |= shown(robot, turned(q, pattern.turn), floor(point, pattern.turn), centres)
    return seen


def balls(count: int, near: float, far: float, seed: int = 14) -> np.ndarray:
    """(count, 3) ball centres at random on the floor from ``near`` to ``far`` [m] of the
    origin (uniform in distance and bearing), one radius up."""
    rng = np.random.default_rng(seed)
    return centred(rng.uniform(near, far, count), rng.uniform(-math.pi, math.pi, count))


def centred(distance: np.ndarray, bearing: np.ndarray) -> np.ndarray:
    """(m, 3) the centres of balls on the floor at ``distance`` [m], ``bearing`` [rad] (m,)."""
    x, y = distance * np.cos(bearing), distance * np.sin(bearing)
    return np.stack([x, y, np.full_like(x, RADIUS)], axis=1)


def test_the_floor_search_shows_a_ball_anywhere_on_the_floor_it_may_lie_on(robot, standing):
    near, far = SEARCH_FLOOR
    pattern = floor_search(robot, standing, radius=RADIUS, near=near, far=far)
    centres = balls(400, near, far)
    seen = covered(robot, standing, pattern, centres)
    missed = centres[~seen]
    assert seen.all(), f"{len(missed)} balls not shown, e.g. at {missed[:3].round(2).tolist()}"
    # at the feet, all around: the circle at the near edge
    bearings = np.linspace(-math.pi, math.pi, 73)
    ring = centred(np.full_like(bearings, near), bearings)
    assert covered(robot, standing, pattern, ring).all()


def test_the_session_8_pattern_missed_a_ball_near_the_feet(robot, standing):
    # the negative control: the gaze on floor points 1.8 m away, turning pi with it
    old = SearchPattern()
    near = balls(200, SEARCH_FLOOR[0], 0.8)
    assert covered(robot, standing, old, near).mean() < 0.5
    far = balls(200, 1.2, 3.0)
    assert covered(robot, standing, old, far).mean() > 0.9  # what it was made for


def test_the_floor_search_points_keep_the_gaze_limits(robot, standing):
    near, far = SEARCH_FLOOR
    pattern = floor_search(robot, standing, radius=RADIUS, near=near, far=far)
    jumps = np.abs(np.diff([0.0, *pattern.bearings]))
    assert np.all(jumps < math.pi / 2)
    distances = {d for _, d in pattern.points}
    assert pattern.points[-1][1] == max(distances)  # the turn sweeps the farthest ring
    assert {d for _, d in pattern.after} == distances - {max(distances)}
    assert floor_search(robot, standing, radius=RADIUS, near=near, far=far) is pattern  # cached


def test_a_floor_search_with_near_beyond_far_is_refused(robot, standing):
    with pytest.raises(InvalidInput, match="0 < near < far"):
        floor_search(robot, standing, radius=RADIUS, near=2.0, far=1.0)


@pytest.mark.slow  # a camera run with the whole search
def test_the_ball_rolled_behind_the_robot_near_its_feet_is_found():
    # the MuJoCo ball sweep seed 82 run 38: "camera perception did not find the target"; the
    # ball behind the robot rolled at 2.58 s to 0.8 m of the feet, nearer than the 1.8 m
    # gaze points' images
    result = run_scenario(
        "ball",
        sim="kinematic",
        perception="camera",
        seed=1515650856,
        target=(1.0296, -0.0663, 0.1),
        start_yaw=-2.9163,
        move=(-0.2717, -0.1893),
        move_at=2.5815,
        move_speed=0.9986,
        drift=0.0293,
        light=(0.743, -66.8075, 59.8596),
        distractor=(0.9326, 0.5037),
    )
    assert result.success, result.reason


@pytest.mark.parametrize("name", ["g1", "talos"])
def test_cameras_that_cannot_show_the_near_floor_have_no_floor_search(name):
    # G1 has no neck (its waist turns the cameras), Talos' head cameras look ahead: neither
    # shows a ball at 0.3 m; the runner then keeps the default pattern
    other = load_robot(name)
    q = ready(other, RunSettings().for_robot(other).control.zc)
    with pytest.raises(InvalidInput, match="no search pattern of the cameras covers"):
        floor_search(other, q, radius=RADIUS, near=SEARCH_FLOOR[0], far=SEARCH_FLOOR[1])
