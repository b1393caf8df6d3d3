"""A MuJoCo stage for measuring perception: JVRC-1 standing before a ball, seen by its head cameras.

The robot's posture is set with `MujocoSim.reset` (nothing is simulated unless the caller steps
``stage.sim``); the ball is placed with `MujocoSim.set_object_state`. The camera poses handed
to perception come from the measured joint state (`MujocoSim.q_measured`) through the robot model,
as on the real robot; the images are MuJoCo's renders of ``left_camera`` and ``right_camera``.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike

from locoman.errors import InvalidInput
from locoman.perception.camera import CameraModel, Pose
from locoman.perception.gaze import camera_poses
from locoman.robots import Robot
from locoman.sim import Ball, MujocoSim, SceneObject, SimParams, StereoCameras


class BallStage:
    """JVRC-1 and one ball in MuJoCo, rendered by the robot's stereo cameras.

    Args:
        robot: the robot (JVRC-1 when None).
        ball: the ball (radius 0.10 m, orange-red, when None).
        objects: other scene objects (a table...), besides the ground.
        camera_size: (width, height) of the camera images [px].
        cache_dir: MuJoCo model cache folder (the simulator's default when None).

    Raises `RendererUnavailable` (naming the fix) when no headless OpenGL backend starts.
    """

    def __init__(
        self,
        robot: Robot | None = None,
        *,
        ball: Ball | None = None,
        objects: Sequence[SceneObject] = (),
        camera_size: tuple[int, int] = (320, 240),
        cache_dir: Path | None = None,
    ):
        self.robot = robot if robot is not None else Robot()
        self.ball = ball if ball is not None else Ball()
        params = SimParams(camera_size=camera_size)
        self.sim = MujocoSim(self.robot, [self.ball, *objects], params=params, cache_dir=cache_dir)
        self.cameras = StereoCameras(self.sim)
        self.camera = CameraModel.from_description(
            self.robot.description, width=camera_size[0], height=camera_size[1]
        )

    def set_state(
        self,
        q: np.ndarray | None = None,
        ball: ArrayLike | None = None,
        ball_velocity: ArrayLike | None = None,
    ) -> None:
        """Robot at ``q`` (half-sitting when None), at rest; ball centre at ``ball`` (world [m],
        its initial position when None), unrotated, rolling at ``ball_velocity`` [m/s] (at rest
        when None)."""
        self.sim.reset(q)
        position = self.ball_position() if ball is None else _vector(ball, "ball position")
        velocity = None if ball_velocity is None else _vector(ball_velocity, "ball velocity")
        self.sim.set_object_state(self.ball.name, position, velocity)

    def ball_position(self) -> np.ndarray:
        """Centre of the ball, world [m]."""
        return self.sim.object_state(self.ball.name).position

    def camera_poses(self) -> tuple[Pose, Pose]:
        """(T_world_left, T_world_right) from the measured joint state."""
        return camera_poses(self.robot, self.sim.q_measured())

    def capture(self) -> tuple[tuple[np.ndarray, np.ndarray], tuple[Pose, Pose]]:
        """((left, right) RGB images, (T_world_left, T_world_right)) of the current state."""
        images = self.cameras.capture()
        return (images.left, images.right), self.camera_poses()

    def close(self) -> None:
        """Free the rendering context."""
        self.cameras.close()

    def __enter__(self) -> BallStage:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def _vector(value: ArrayLike, what: str) -> np.ndarray:
    v = np.asarray(value, dtype=float)
    if v.shape != (3,) or not np.all(np.isfinite(v)):
        raise InvalidInput(f"{what} must be 3 finite numbers, got {np.shape(value)}")
    return v
