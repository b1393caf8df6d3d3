"""Shared fixtures: JVRC-1's head cameras at half-sitting, the camera model, the ball colour,
and the MuJoCo stage that renders them (skipped without a headless OpenGL backend)."""

from __future__ import annotations

import pinocchio as pin
import pytest

from locoman.bench.stage import BallStage
from locoman.errors import RendererUnavailable
from locoman.perception import BALL_HUE, CameraModel, ColorModel
from locoman.robots import Robot


@pytest.fixture(scope="session")
def head_poses() -> tuple[pin.SE3, pin.SE3]:
    """(T_world_left, T_world_right) of JVRC-1's cameras at half-sitting."""
    robot = Robot()
    q = robot.half_sitting()
    return robot.frame_placement("left_camera", q), robot.frame_placement("right_camera", q)


@pytest.fixture(scope="session")
def camera() -> CameraModel:
    return CameraModel()


@pytest.fixture(scope="session")
def orange() -> ColorModel:
    return ColorModel.from_hsv_range(BALL_HUE)


@pytest.fixture(scope="module")
def stage(tmp_path_factory, without_renderer):
    """JVRC-1 and a ball in MuJoCo, rendered by the head cameras (one per test module)."""
    try:
        stage = BallStage(cache_dir=tmp_path_factory.mktemp("mujoco_cache"))
    except RendererUnavailable as e:
        without_renderer(e)
    yield stage
    stage.close()
