"""Perception in the loop: the target estimate at its rate of simulated time.

At each due update (`Estimator.due`), the camera poses come from the measured configuration
through the robot model (its ``left_camera`` and ``right_camera`` frames), the images are
rendered only when the estimator needs them (`StereoCameras` on MuJoCo; on the kinematic
simulator, which renders nothing, a ray-traced scene: the target's `TargetModel.scene`, by
default the ball on a tiled floor, `ball_on_ground`), and the estimate is recorded with the
ground truth, its error, and whether the true target was inside both images. The camera
pipeline looks for the scenario's `TargetModel` (the orange ball, a door's green handle bar);
the point it sees, whose view is recorded, is the object's position plus the target's offset
(`TargetModel.seen_point`). A run's `Scenery` (light, distractor) shades the synthetic images;
MuJoCo has it in its model. MuJoCo also renders where the robot sees its own body (its feet as
it walks, its arm and hand as it reaches): the estimator takes those pixels as occluders
(`CamShiftTracker`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import pinocchio as pin

from locoman.perception import BALL, CameraModel, TargetModel
from locoman.perception.gaze import camera_poses
from locoman.perception.pipeline import Estimate, make_estimator
from locoman.perception.synthetic import ball_on_ground
from locoman.robots import Robot
from locoman.scenarios.scenery import Scenery
from locoman.sim.cameras import StereoCameras
from locoman.sim.mujoco_sim import MujocoSim
from locoman.sim.protocol import Simulator


@dataclass(frozen=True)
class PerceptionUpdate:
    """One perception update: the `Estimate` and whether the target was in both images."""

    estimate: Estimate
    in_view: bool

    def to_dict(self) -> dict[str, Any]:
        """JSON form: the estimate's (``t``, ``position``, ``truth``, ``error``, ``found``,
        ``measurement``, ``covariance``, ``measurement_covariance``) and ``in_view``."""
        return {**self.estimate.to_dict(), "in_view": self.in_view}


class Perception:
    """Runs the estimator ``name`` on ``simulator``'s view of the object ``target_object``.

    Args:
        name: ``ideal``, ``noisy`` or ``camera`` (`make_estimator`).
        simulator: where the robot and the object are.
        target_object: the object's name in the simulator.
        target: what the camera pipeline looks for (the orange ball `BALL` when None).
        radius: the object's radius, for the kinematic simulator's synthetic images of a ball
            (a target without its own `TargetModel.scene`) [m].
        rate: perception updates per second of simulated time [Hz].
        seed: seed of the perception noise (and of the synthetic images' pixel noise).
        scenery: the light and the distractor of the synthetic images (`Scenery`; MuJoCo has
            them in its model).
    """

    def __init__(
        self,
        name: str,
        simulator: Simulator,
        target_object: str,
        *,
        target: TargetModel | None = None,
        radius: float,
        rate: float = 10.0,
        seed: int = 0,
        scenery: Scenery | None = None,
    ):
        self.name = name
        self.simulator = simulator
        self.scenery = scenery if scenery is not None else Scenery()
        self.target_object = target_object
        self.radius = radius
        self.robot: Robot = simulator.robot
        width, height = simulator.params.camera_size
        self.camera = CameraModel.from_description(
            self.robot.description, width=width, height=height
        )
        self.target = target if target is not None else BALL
        self.estimator = make_estimator(
            name, rate=rate, camera=self.camera, seed=seed, target=self.target
        )
        self._data = self.robot.model.createData()  # the controller owns robot.data
        self._stereo: StereoCameras | None = None
        if self.estimator.needs_images and isinstance(simulator, MujocoSim):
            self._stereo = StereoCameras(simulator)
        self.rng = np.random.default_rng(seed)
        self.updates: list[PerceptionUpdate] = []
        self._view: tuple[tuple[pin.SE3, pin.SE3], list[np.ndarray] | None] | None = None

    def camera_poses(self) -> tuple[pin.SE3, pin.SE3]:
        """World poses of the left and right cameras at the measured configuration."""
        return camera_poses(self.robot, self.simulator.q_measured(), self._data)

    def eye(self) -> np.ndarray:
        """(3,) the midpoint of the two cameras at the measured configuration [m]."""
        return np.mean([pose.translation for pose in self.camera_poses()], axis=0)

    def update(self, t: float) -> Estimate | None:
        """The update due at ``t`` [s] (None when none is due)."""
        if not self.estimator.due(t):
            return None
        truth = np.asarray(self.simulator.object_state(self.target_object).position, dtype=float)
        poses = self.camera_poses()
        images, masks = self._images(truth, poses) if self.estimator.needs_images else (None, None)
        estimate = self.estimator.update(t, truth, images, poses, masks)
        self._view = poses, masks
        point = self.target.seen_point(truth)
        seen = all(bool(self.camera.in_image(self.camera.project(point, T))) for T in poses)
        self.updates.append(PerceptionUpdate(estimate, seen))
        return estimate

    def shows(self, position: np.ndarray) -> bool:
        """Whether the last update's images show the object if it is at ``position`` (3,)
        [m]: `frames` it, and none of the robot's own pixels (the occluder masks, MuJoCo)
        within its apparent radius (plus 2 px) of it (False before any update)."""
        return self._in_images(position, masked=True)

    def frames(self, position: np.ndarray) -> bool:
        """Whether the last update's images frame the object if it is at ``position`` (3,)
        [m], the robot's own body aside: its seen point inside both images at least its
        apparent radius (plus 2 px) from their edges (False before any update)."""
        return self._in_images(position, masked=False)

    def _in_images(self, position: np.ndarray, *, masked: bool) -> bool:
        """`frames` (``masked``: and `shows`) the object at ``position`` (3,) [m]."""
        if self._view is None:
            return False
        poses, masks = self._view
        point = self.target.seen_point(np.asarray(position, dtype=float))
        for i, pose in enumerate(poses):
            uv = self.camera.project(point, pose)
            distance = float(np.linalg.norm(point - pose.translation))
            reach = self.camera.fx * self.radius / max(distance, 1e-6) + _MARGIN
            if not bool(self.camera.in_image(uv, margin=reach)):
                return False
            if masked and masks is not None and _covered(masks[i], uv, reach):
                return False
        return True

    def in_view_fraction(self) -> float:
        """Share of the updates with the true target inside both images (nan before any)."""
        if not self.updates:
            return float("nan")
        return sum(u.in_view for u in self.updates) / len(self.updates)

    def _images(
        self, truth: np.ndarray, poses: tuple[pin.SE3, pin.SE3]
    ) -> tuple[list[np.ndarray], list[np.ndarray] | None]:
        """The (left, right) images and the robot's own pixels in them (None: not rendered)."""
        if self._stereo is not None:
            capture = self._stereo.capture()
            return [capture.left, capture.right], list(self._stereo.self_masks())
        if self.target.scene is not None:
            scene = self.target.scene(truth)
        else:
            scene = ball_on_ground(self.target.seen_point(truth), radius=self.radius)
        scene = self.scenery.synthetic(scene, self.target)
        return [scene.render(self.camera, T, rng=self.rng) for T in poses], None

    def close(self) -> None:
        """Free the rendering context, if any."""
        if self._stereo is not None:
            self._stereo.close()


_MARGIN = 2.0
"""Pixels beyond the object's apparent radius that `Perception.shows` wants clear [px]."""


def _covered(mask: np.ndarray, uv: np.ndarray, radius: float) -> bool:
    """Whether ``mask`` (H, W) bool has a pixel in the square of half side ``radius`` [px]
    around ``uv`` (2,) [px]."""
    height, width = mask.shape
    u0, u1 = max(int(uv[0] - radius), 0), min(int(uv[0] + radius) + 1, width)
    v0, v1 = max(int(uv[1] - radius), 0), min(int(uv[1] + radius) + 1, height)
    return bool(mask[v0:v1, u0:u1].any())
