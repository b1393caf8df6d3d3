"""The robot's stereo cameras rendered from the simulation, as RGB images for perception, with
the pixels where the robot sees its own body (its arms, hands and feet are in the view as it
walks to and reaches for an object)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from locoman.sim.mujoco_sim import MujocoSim
from locoman.sim.render import Renderer
from locoman.sim.robot_model import CAMERA_FRAMES, robot_names


@dataclass(frozen=True)
class StereoImages:
    """One stereo capture.

    Attributes:
        time: simulated time of the capture [s].
        left, right: (height, width, 3) uint8 RGB images.
    """

    time: float
    left: np.ndarray
    right: np.ndarray


class StereoCameras:
    """Renders the robot's ``left_camera`` and ``right_camera`` at their model resolution
    (`SimParams.camera_size`, 320 x 240 by default) through one offscreen context.

    Args:
        sim: the simulation to look into.
    """

    def __init__(self, sim: MujocoSim):
        self.sim = sim
        m = sim.model
        self._left = m.camera(CAMERA_FRAMES[0]).id
        width, height = (int(v) for v in m.cam_resolution[self._left])
        self.width, self.height = width, height
        self._renderer = Renderer(m, width=width, height=height)
        root = m.body(robot_names(sim.robot).root).id
        self._robot_geoms = m.body_rootid[m.geom_bodyid] == root

    def intrinsics(self) -> np.ndarray:
        """(3, 3) pinhole matrix K of both cameras (OpenCV convention, pixels), pixel centres at
        integer coordinates: the principal point is ((width - 1) / 2, (height - 1) / 2), as in
        `locoman.perception.CameraModel` (MuJoCo's optical axis passes through the middle of
        the image, between the two central pixels of an even width)."""
        fovy = math.radians(float(self.sim.model.cam_fovy[self._left]))
        f = self.height / 2.0 / math.tan(fovy / 2.0)
        cx, cy = (self.width - 1) / 2.0, (self.height - 1) / 2.0
        return np.array([[f, 0.0, cx], [0.0, f, cy], [0.0, 0.0, 1.0]])

    def capture(self) -> StereoImages:
        """Both images of the current state."""
        left, right = (self._renderer.render(self.sim.data, name) for name in CAMERA_FRAMES)
        return StereoImages(time=self.sim.time, left=left, right=right)

    def self_masks(self) -> tuple[np.ndarray, np.ndarray]:
        """(left, right) (height, width) bool: where each camera sees a geom of the robot's own
        body, in the current state (a segmentation render per camera, as long as `capture`)."""
        left, right = (self._renderer.render_geoms(self.sim.data, n) for n in CAMERA_FRAMES)
        return self._robot_pixels(left), self._robot_pixels(right)

    def _robot_pixels(self, geoms: np.ndarray) -> np.ndarray:
        return (geoms >= 0) & self._robot_geoms[np.maximum(geoms, 0)]

    def close(self) -> None:
        """Free the rendering context."""
        self._renderer.close()

    def __enter__(self) -> StereoCameras:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
