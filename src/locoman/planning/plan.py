"""The result of footstep-and-posture planning, and its JSON form (docs/json.md)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from locoman.geometry import Footstep
from locoman.robots import Robot, StepLimits
from locoman.tasks import Obstacle
from locoman.tasks.grasp_stance import GraspStance


@dataclass(frozen=True)
class RobotFrames:
    """What a plan publishes about the robot so it can be checked from the plan alone.

    Attributes:
        joint_names: Pinocchio joint order of ``final_q`` (free flyer ``root_joint`` first).
        sole_frame: URDF parent frame of each sole frame, by side.
        sole_offset: sole centre in that parent frame, by side [m].
        sole_length: sole rectangle length [m].
        sole_width: sole rectangle width [m].
        hand_frame: URDF parent frame of the palm frame of the planned hand (of the right
            one for both hands: the left mirrors it).
        hand_offset: palm point in that parent frame [m].
        step_limits: step limits of a left step (a right step mirrors dy and dyaw).
        robot: the robot's name, the absolute path of the URDF loaded and the locked joints'
            values [rad], enough to rebuild the model from the URDF alone.
    """

    joint_names: list[str]
    sole_frame: dict[str, str]
    sole_offset: dict[str, list[float]]
    sole_length: float
    sole_width: float
    hand_frame: str
    hand_offset: list[float]
    step_limits: StepLimits
    robot: dict[str, Any] = field(default_factory=dict)

    @staticmethod
    def of(robot: Robot, hand: str) -> RobotFrames:
        """The frames of ``robot`` for a plan with ``hand``."""
        frames = robot.description.frames
        soles = {side: frames[robot.sole_frame(side)] for side in ("left", "right")}
        palm = frames[robot.palm_frame("right" if hand == "both" else hand)]
        return RobotFrames(
            joint_names=list(robot.joint_names),
            sole_frame={side: spec.parent for side, spec in soles.items()},
            sole_offset={side: list(spec.translation) for side, spec in soles.items()},
            sole_length=robot.description.sole.length,
            sole_width=robot.description.sole.width,
            hand_frame=palm.parent,
            hand_offset=list(palm.translation),
            step_limits=robot.description.step_limits,
            robot={
                "name": robot.description.name,
                "urdf": str(robot.description.resolve_urdf().resolve()),
                "locked": robot.locked_values(),
            },
        )


@dataclass(frozen=True)
class Plan:
    """Footsteps and final posture that bring a palm point to a target.

    Attributes:
        status: ``"reached"``, ``"unreachable"``, ``"timeout"`` (a replan stopped at its
            deadline in a state where every constraint holds, the palm not yet on the target)
            or ``"stuck"`` (a replan at a fixed point that misses only obstacle rows).
        reason: one line saying why when unreachable, else ``""``.
        target: (3,) palm point target in the world [m].
        hand: ``left``, ``right`` or ``both``.
        orientation: None, ``"palm_down"`` or a (3, 3) rotation of the palm frame.
        footsteps: the two current feet (the other foot, then the support foot), then the
            planned steps in order. When unreachable: the two current feet only.
        final_q: (nq,) final configuration (free flyer x y z qx qy qz qw, then joints); when
            unreachable, the start configuration.
        hand_error: distance from the palm point at ``final_q`` to the target [m].
        com_margin: signed distance of the CoM projection inside the final support polygon [m].
        com: (3,) centre of mass at ``final_q`` in the world [m].
        iterations: Gauss-Newton iterations done.
        timing_ms: wall time of the planning [ms].
        history: footstep poses (k+2, 3) at every iteration, as the chain deployed.
        obstacles: the ground obstacles planned around.
        frames: robot frames and limits that the plan is checked against.
        grasp_stance: what its final stance was planned to allow (`GraspStance`), if anything:
            a replan keeps it.
    """

    status: str
    reason: str
    target: np.ndarray
    hand: str
    orientation: str | np.ndarray | None
    footsteps: list[Footstep]
    final_q: np.ndarray
    hand_error: float
    com_margin: float
    com: np.ndarray
    iterations: int
    timing_ms: float
    frames: RobotFrames
    history: list[np.ndarray] = field(default_factory=list)
    obstacles: tuple[Obstacle, ...] = ()
    grasp_stance: GraspStance | None = None

    @property
    def reached(self) -> bool:
        """True when the plan reaches the target."""
        return self.status == "reached"

    @property
    def steps(self) -> int:
        """Number of planned steps (footsteps after the two current feet)."""
        return len(self.footsteps) - 2

    def to_dict(self) -> dict[str, Any]:
        """JSON form of docs/json.md (plain lists and numbers)."""
        fr = self.frames
        orientation = self.orientation
        if isinstance(orientation, np.ndarray):
            orientation = orientation.tolist()
        return {
            "status": self.status,
            "reason": self.reason,
            "target": [float(v) for v in self.target],
            "hand": self.hand,
            "orientation": orientation,
            "footsteps": [f.to_dict() for f in self.footsteps],
            "final_q": [float(v) for v in self.final_q],
            "joint_names": list(fr.joint_names),
            "hand_error": self.hand_error,
            "com_margin": self.com_margin,
            "com": [float(v) for v in self.com],
            "step_limits": fr.step_limits.as_dict(),
            "sole": {
                "frame": dict(fr.sole_frame),
                "offset": {k: list(v) for k, v in fr.sole_offset.items()},
                "length": fr.sole_length,
                "width": fr.sole_width,
            },
            "hand_frame": fr.hand_frame,
            "hand_offset": list(fr.hand_offset),
            "timing_ms": self.timing_ms,
            "iterations": self.iterations,
            "obstacles": [o.to_dict() for o in self.obstacles],
            "robot": dict(fr.robot),
        }

    def __repr__(self) -> str:
        extra = f", reason={self.reason!r}" if self.reason else ""
        return (
            f"Plan({self.status}, {self.hand} hand -> {np.round(self.target, 3).tolist()}, "
            f"{self.steps} steps, hand_error={self.hand_error * 1000:.2f} mm, "
            f"com_margin={self.com_margin * 100:.1f} cm, {self.iterations} iterations, "
            f"{self.timing_ms:.0f} ms{extra})"
        )
