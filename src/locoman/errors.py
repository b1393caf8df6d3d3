"""Exceptions of locoman: one root, specific subclasses that carry what went wrong.

Every error that reaches a user names what was wrong and, where it applies, what is allowed.
The command line maps `InvalidInput` (and its subclasses) to exit code 2.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any


class LocomanError(Exception):
    """Root of every error raised on purpose by locoman."""


class InvalidInput(LocomanError, ValueError):
    """A value given by the user (CLI, constructor, ``set_target``) is out of its allowed range."""


class InvalidProblem(InvalidInput):
    """A hierarchical QP is malformed: shapes, non-finite numbers, ``lower > upper``.

    Attributes:
        level: index of the offending level (None for the variable bounds).
        row: index of the offending row inside that level (None when the whole level is wrong).
    """

    def __init__(self, message: str, *, level: int | None = None, row: int | None = None):
        super().__init__(message)
        self.level = level
        self.row = row


class HqpError(LocomanError):
    """A QP backend failed on a well-formed problem; ``problem`` holds what it was given."""

    def __init__(self, message: str, *, backend: str, problem: Any = None):
        super().__init__(message)
        self.backend = backend
        self.problem = problem


class NotFound(InvalidInput, KeyError):
    """A name was looked up among a known set and is not in it; lists the valid names in order."""

    kind = "name"

    def __init__(self, name: str, available: Iterable[str]):
        self.name = name
        self.available = list(available)
        super().__init__(f"unknown {self.kind} {name!r}; valid: {', '.join(self.available)}")

    def __str__(self) -> str:  # KeyError would quote the message
        return str(self.args[0])


class FrameNotFound(NotFound):
    """A frame name is not in the robot model."""

    kind = "frame"


class JointNotFound(NotFound):
    """A joint name is not in the robot model."""

    kind = "joint"


class UnknownChoice(NotFound):
    """A named option (backend, scenario, strategy...) is not one of the valid choices."""

    kind = "choice"

    def __init__(self, what: str, name: str, available: Iterable[str]):
        self.kind = what
        super().__init__(name, available)


class RobotDescriptionError(LocomanError):
    """A robot description cannot be loaded or is inconsistent with its URDF."""


class SimulationError(LocomanError):
    """The physics simulator cannot be built or cannot go on (e.g. a model input is wrong)."""


class SimulationDiverged(SimulationError):
    """The physics diverged (non-finite state, runaway speeds, MuJoCo warnings).

    Attributes:
        time: simulated time at which it was detected [s].
        reason: what was detected.
    """

    def __init__(self, reason: str, *, time: float):
        super().__init__(f"simulation diverged at t = {time:.3f} s: {reason}")
        self.time = time
        self.reason = reason


class RendererUnavailable(SimulationError):
    """No headless OpenGL backend (EGL or OSMesa) can start; the message names the fix."""


class ImageShapeError(InvalidInput):
    """An image does not have the shape its camera model expects, (height, width, 3)."""

    def __init__(self, name: str, got: tuple[int, ...], expected: tuple[int, ...]):
        self.name = name
        self.got = got
        self.expected = expected
        super().__init__(f"{name} has shape {got}; the camera model expects {expected}")


class VideoError(LocomanError):
    """A video file cannot be written (codec or path)."""
