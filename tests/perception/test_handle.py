"""The door handle's detector (the camera pipeline on a green bar, `DoorScenario.camera_target`)
on MuJoCo renders of the door: the handle's reference point within its bound over the distances
of the approach, no position when the robot's hand hides part of it (occluded, from the self
masks), lost when it is out of view; and on the kinematic simulator's synthetic images."""

from __future__ import annotations

import numpy as np
import pytest

from locoman.bench.stage import BallStage
from locoman.errors import InvalidInput, RendererUnavailable
from locoman.perception import BALL, CameraEstimator, TargetModel, TrackStatus, make_estimator
from locoman.perception.gaze import camera_poses, gaze_posture
from locoman.planning import FootstepPlanner
from locoman.robots import Robot
from locoman.scenarios.door import DoorScenario
from locoman.sim import Ball, Door

HANDLE_ERROR = 0.02
"""[m] bound on one measurement of the handle's reference point at 0.5 to 1.6 m (the approach:
the door starts 1.2 to 2.0 m ahead, 1.5 m by default). The ball's largest error on the same
renders is 0.9 cm at 1.5 m and 2.4 cm at 2 m (docs/perception.md); the handle's blob has a
fifteenth of the ball's pixels (about 40 px^2 at 1.5 m), and over 90 random placements at 0.5
to 2 m its largest error was 1.7 cm (mean 0.4 to 0.7 cm); straight ahead, as here, 0.5 cm."""
OUT_OF_SIGHT = Ball(position=(-3.0, 0.0, 0.1))  # the stage's ball, behind the robot


def _stage(door: Door, tmp_path_factory, without_renderer) -> BallStage:
    try:
        return BallStage(
            ball=OUT_OF_SIGHT, objects=[door], cache_dir=tmp_path_factory.mktemp("cache")
        )
    except RendererUnavailable as e:
        without_renderer(e)
        raise


@pytest.fixture(scope="module")
def scenario() -> DoorScenario:
    return DoorScenario()


@pytest.fixture(scope="module")
def door_stage(scenario, tmp_path_factory, without_renderer):
    stage = _stage(scenario.door, tmp_path_factory, without_renderer)
    yield stage
    stage.close()


def _hinge(door: Door) -> np.ndarray:
    return np.array([*door.hinge_position, 0.0])


def _standing_before(robot: Robot, door: Door, distance: float, side: float) -> np.ndarray:
    """Half-sitting ``distance`` [m] before the handle's end and ``side`` [m] to its left,
    looking at the handle's visible middle."""
    q = robot.half_sitting().copy()
    end = door.handle(0.0)
    q[:2] = end[0] - distance, end[1] + side
    return gaze_posture(robot, door.handle_centre(0.0), q)


@pytest.mark.parametrize("distance", [0.5, 1.0, 1.6])
@pytest.mark.parametrize("side", [-0.2, 0.0, 0.2])
def test_the_handle_is_measured_within_its_bound(door_stage, scenario, distance, side):
    door = scenario.door
    door_stage.set_state(_standing_before(door_stage.robot, door, distance, side))
    images, poses = door_stage.capture()
    estimator = CameraEstimator(target=scenario.camera_target(), camera=door_stage.camera)
    estimate = estimator.update(0.0, _hinge(door), images, poses, door_stage.cameras.self_masks())
    assert all(track.status is TrackStatus.TRACKING for track in estimator.last_tracks)
    assert estimate.found and estimate.error < HANDLE_ERROR
    # what was measured is the handle: the offset takes its visible middle to the hinge
    measured = estimate.measurement + scenario.camera_target().offset
    assert np.linalg.norm(measured - door.handle_centre(0.0)) < HANDLE_ERROR


def test_out_of_view_the_handle_is_lost_and_gives_no_position(door_stage, scenario):
    door = scenario.door
    q = _standing_before(door_stage.robot, door, 1.0, 0.0)
    q[3:7] = [0.0, 0.0, np.sin(np.pi / 4), np.cos(np.pi / 4)]  # turned 90 degrees left
    door_stage.set_state(q)
    images, poses = door_stage.capture()
    estimator = CameraEstimator(target=scenario.camera_target(), camera=door_stage.camera)
    estimate = estimator.update(0.0, _hinge(door), images, poses)
    assert all(track.status is TrackStatus.LOST for track in estimator.last_tracks)
    assert not estimate.found and estimate.position is None


def test_the_handle_under_the_grasping_hand_is_occluded_not_measured(door_stage, scenario):
    """At the planner's final posture the right hand covers the handle's end in both images:
    with the robot's self masks both blobs are occluded and nothing is measured; without, the
    cut bar is triangulated centimetres off (1.3 cm measured, 3 noise standard deviations)."""
    door = scenario.door
    plan = FootstepPlanner(door_stage.robot).plan(
        door.handle(0.0), hand="right", obstacles=scenario.obstacles()
    )
    assert plan.reached
    door_stage.set_state(plan.final_q)
    images, poses = door_stage.capture()
    masks = door_stage.cameras.self_masks()
    target = scenario.camera_target()
    blind = CameraEstimator(target=target, camera=door_stage.camera)
    assert blind.update(0.0, _hinge(door), images, poses).error > 0.008
    estimator = CameraEstimator(target=target, camera=door_stage.camera)
    estimate = estimator.update(0.0, _hinge(door), images, poses, masks)
    assert all(track.status is TrackStatus.OCCLUDED for track in estimator.last_tracks)
    assert not estimate.found and estimate.measurement is None


def test_the_handle_is_measured_on_synthetic_images(scenario):
    """The kinematic simulator's images (`TargetModel.scene`: the bar as a row of spheres
    before the leaf's plane), from 1.5 m."""
    robot = Robot()
    door = scenario.door
    poses = camera_poses(robot, _standing_before(robot, door, 1.5, 0.0))
    target = scenario.camera_target()
    camera = CameraEstimator().camera
    rng = np.random.default_rng(0)
    images = [target.scene(_hinge(door)).render(camera, T, rng=rng) for T in poses]
    estimate = CameraEstimator(target=target, camera=camera).update(
        0.0, _hinge(door), images, poses
    )
    assert estimate.found and estimate.error < HANDLE_ERROR


def test_bad_target_model(scenario):
    color = scenario.camera_target().color
    with pytest.raises(InvalidInput, match=r"^target offset must be 3 finite numbers \[m\]"):
        TargetModel(color, offset=np.zeros(2))
    with pytest.raises(InvalidInput, match=r"^target max_size_mismatch must be > 0 px, got 0"):
        TargetModel(color, max_size_mismatch=0.0)


def test_noisy_perception_measures_where_the_cameras_would_look(head_poses):
    """``noisy`` puts its noise and its view check on the target's seen point: an object whose
    own position is out of view but whose offset point is in view is measured, near its
    position."""
    position = np.array([2.0, -3.0, 0.1])  # 3 m to the right: out of view
    offset = TargetModel(BALL.color, offset=np.array([0.0, 3.0, 0.0]))  # seen straight ahead
    assert not make_estimator("noisy", seed=0).update(0.0, position, None, head_poses).found
    estimate = make_estimator("noisy", seed=0, target=offset).update(
        0.0, position, None, head_poses
    )
    assert estimate.found and estimate.error < 0.02
