"""MP4 videos of a simulation, seen from the camera that follows the robot, with the planned
footprints drawn on the ground; `RunVideo` films a scenario run as one of its observers."""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Protocol

import cv2
import mujoco

from locoman.errors import InvalidInput, VideoError
from locoman.geometry import yaw_rotation
from locoman.scenarios.loop import Tick
from locoman.sim.mujoco_sim import MujocoSim
from locoman.sim.render import Marker, Renderer
from locoman.sim.robot_model import TRACK_CAMERA

FOOTPRINT_RGBA = {"left": (0.15, 0.45, 1.0, 0.55), "right": (1.0, 0.25, 0.2, 0.55)}
FOOTPRINT_THICKNESS = 0.002  # [m]


class Footprint(Protocol):
    """Anything with a side and a sole-centre pose on the ground (planner footsteps)."""

    @property
    def side(self) -> str: ...  # "left" or "right"

    @property
    def x(self) -> float: ...  # [m]

    @property
    def y(self) -> float: ...  # [m]

    @property
    def yaw(self) -> float: ...  # [rad]


def footprint_markers(
    footprints: Iterable[Footprint], *, length: float, width: float
) -> list[Marker]:
    """Thin boxes of the sole's ``length`` x ``width`` [m] lying on the ground."""
    markers = []
    for fp in footprints:
        markers.append(
            Marker(
                type=mujoco.mjtGeom.mjGEOM_BOX,
                size=(length / 2.0, width / 2.0, FOOTPRINT_THICKNESS / 2.0),
                pos=(fp.x, fp.y, FOOTPRINT_THICKNESS / 2.0),
                rotation=yaw_rotation(fp.yaw),
                rgba=FOOTPRINT_RGBA.get(fp.side, (0.5, 0.5, 0.5, 0.55)),
            )
        )
    return markers


class VideoRecorder:
    """Writes frames of ``sim`` into an MP4 file (OpenCV, ``mp4v``) at a fixed frame rate of
    simulated time: call `maybe_capture` after every step. Frames fall due every ``1 / fps``
    seconds of simulated time from the time of creation (make a new recorder after a reset).

    Args:
        sim: the simulation.
        path: the MP4 file to write.
        fps: frames per simulated second.
        width, height: frame size [px].
        camera: a model camera (default: the one following the robot).
    """

    def __init__(
        self,
        sim: MujocoSim,
        path: str | Path,
        *,
        fps: float = 30.0,
        width: int = 640,
        height: int = 360,
        camera: str = TRACK_CAMERA,
    ):
        if fps <= 0:
            raise InvalidInput(f"fps must be > 0, got {fps}")
        self.sim = sim
        self.path = Path(path)
        self.fps = fps
        self.camera = camera
        self.frames = 0
        self._open = True
        self._markers: list[Marker] = []
        self._footprints: Sequence[Footprint] = ()
        self._next = sim.time
        self._renderer = Renderer(sim.model, width=width, height=height)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        fourcc = cv2.VideoWriter.fourcc(*"mp4v")
        self._writer = cv2.VideoWriter(str(self.path), fourcc, fps, (width, height))
        if not self._writer.isOpened():
            self._renderer.close()
            raise VideoError(f"OpenCV cannot write an mp4v video to {self.path}")

    def set_footprints(self, footprints: Iterable[Footprint]) -> None:
        """Footprints to draw from the next frame on (replacing the previous ones)."""
        sole = self.sim.robot.description.sole
        self._markers = footprint_markers(footprints, length=sole.length, width=sole.width)

    def capture(self) -> None:
        """Render the current state as the next frame."""
        rgb = self._renderer.render(self.sim.data, self.camera, markers=self._markers)
        self._writer.write(cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR))
        self.frames += 1

    def maybe_capture(self) -> bool:
        """Capture a frame if the simulated time has reached the next frame time."""
        if self.sim.time + 1e-9 < self._next:
            return False
        self.capture()
        self._next += 1.0 / self.fps
        return True

    def observe(self, footprints: Sequence[Footprint]) -> None:
        """Draw ``footprints`` (when they changed) and capture a frame when one is due (once
        per control period: `RunVideo`)."""
        if self.sim.time + 1e-9 < self._next:
            return
        if footprints != self._footprints:
            self.set_footprints(footprints)
            self._footprints = footprints
        self.maybe_capture()

    def close(self) -> Path:
        """Finish the file; returns its path."""
        if self._open:
            self._writer.release()
            self._renderer.close()
            self._open = False
        return self.path

    def __enter__(self) -> VideoRecorder:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


class RunVideo:
    """A scenario run's observer (`locoman.scenarios.Observer`) that films it into the MP4
    file ``path`` (`VideoRecorder`, opened on the run's simulator at its first period; MuJoCo
    only), the footprints being walked drawn on the ground.

    Args:
        path: the MP4 file to write.
        fps: frames per simulated second.
        width, height: frame size [px].
    """

    def __init__(self, path: str | Path, *, fps: float = 30.0, width: int = 640, height: int = 360):
        if fps <= 0:
            raise InvalidInput(f"fps must be > 0, got {fps}")
        self.path = Path(path)
        self.fps, self.width, self.height = fps, width, height
        self.recorder: VideoRecorder | None = None

    def on_tick(self, tick: Tick) -> None:
        """Film the period that ``tick`` ends."""
        if self.recorder is None:
            sim = tick.simulator
            if not isinstance(sim, MujocoSim):
                raise InvalidInput(f"a video needs the mujoco simulator, not {type(sim).__name__}")
            self.recorder = VideoRecorder(
                sim, self.path, fps=self.fps, width=self.width, height=self.height
            )
        self.recorder.observe(tick.reference.footprints)

    def close(self) -> None:
        """Finish the file, if the run got to film anything."""
        if self.recorder is not None:
            self.recorder.close()

    def __enter__(self) -> RunVideo:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
