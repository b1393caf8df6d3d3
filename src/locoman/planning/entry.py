"""What the planner checks and reads where a request enters: the start configuration, the
current feet, the default support foot, and goals that are out of range for sure."""

from __future__ import annotations

import numpy as np

from locoman.errors import InvalidInput
from locoman.geometry import other_side, wrap_angle
from locoman.robots import SIDES, Robot, SoleGeometry
from locoman.tasks import DiscObstacle, Obstacle


def validate_start(robot: Robot, q_start: np.ndarray | None) -> np.ndarray:
    """``q_start`` (half-sitting when None) as a normalized configuration within the joint
    limits, both soles flat on the ground; `InvalidInput` otherwise."""
    if q_start is None:
        return robot.half_sitting()
    q = np.asarray(q_start, dtype=float)
    if q.shape != (robot.nq,) or not np.all(np.isfinite(q)):
        raise InvalidInput(f"q_start must be {robot.nq} finite numbers, got shape {q.shape}")
    if np.any(q[7:] < robot.lower_limits) or np.any(q[7:] > robot.upper_limits):
        raise InvalidInput("q_start violates the joint limits")
    q = q.copy()
    q[3:7] /= np.linalg.norm(q[3:7])
    robot.forward(q)
    for side in SIDES:
        M = robot.data.oMf[robot.frame_id(robot.sole_frame(side))]
        if abs(M.translation[2]) > 1e-3 or M.rotation[2, 2] < 1 - 1e-6:
            tilt = float(np.arccos(min(1.0, M.rotation[2, 2])))
            raise InvalidInput(
                f"q_start must stand with both soles flat on the ground; the {side} sole is "
                f"at z = {M.translation[2]:.4f} m, tilted {tilt:.4f} rad"
            )
    return q


def sole_poses(robot: Robot, q: np.ndarray) -> dict[str, np.ndarray]:
    """Footprint poses (x, y, yaw) of the soles at ``q``, by side."""
    robot.forward(q)
    feet = {}
    for side in SIDES:
        M = robot.data.oMf[robot.frame_id(robot.sole_frame(side))]
        yaw = np.arctan2(M.rotation[1, 0], M.rotation[0, 0])
        feet[side] = np.array([M.translation[0], M.translation[1], yaw])
    return feet


def default_support(
    stance: np.ndarray,
    target: np.ndarray,
    hand: str,
    feet: dict[str, np.ndarray],
    stagger: float,
) -> str:
    """The support foot: the front one of ``feet`` when it is more than ``stagger`` [m] ahead
    of the other along the ``stance``'s heading (the rear foot steps first: with the CoM over
    the rear foot, ahead of the pelvis, the front leg stretched straight before lift-off and
    the robot fell, docs/reliability.md class 18), else the one away from a turn over 45
    degrees, else the one opposite the hand."""
    heading = np.array([np.cos(stance[2]), np.sin(stance[2])])
    ahead = float((feet["right"][:2] - feet["left"][:2]) @ heading)  # the right foot's lead
    if abs(ahead) > stagger:
        return "right" if ahead > 0 else "left"
    to_target = target[:2] - stance[:2]
    bearing = wrap_angle(float(np.arctan2(to_target[1], to_target[0]) - stance[2]))
    if bearing > np.pi / 4:
        return "right"
    if bearing < -np.pi / 4:
        return "left"
    return other_side(hand) if hand in SIDES else "left"


def out_of_range(
    target: np.ndarray,
    *,
    hand: str,
    reach_height: float,
    max_walk_distance: float,
    stance: np.ndarray,
    obstacles: tuple[Obstacle, ...],
    feet: dict[str, np.ndarray],
    sole: SoleGeometry,
) -> str:
    """One line when the goal is out of range for sure, else ``""``: below the ground, above
    the ``hand``'s ``reach_height`` [m], farther than ``max_walk_distance`` [m] from the
    ``stance``, inside a tall obstacle, or a current foot on an obstacle."""
    if target[2] < 0:
        return f"target is below the ground (z = {target[2]:.3f} m)"
    if target[2] > reach_height:
        return (
            f"target height {target[2]:.2f} m is above the reach of the {hand} palm "
            f"({reach_height:.2f} m)"
        )
    distance = float(np.linalg.norm(target[:2] - stance[:2]))
    if distance > max_walk_distance:
        return (
            f"target is {distance:.1f} m away, beyond the maximum walking distance "
            f"{max_walk_distance:.1f} m"
        )
    for i, o in enumerate(obstacles):  # a palm reaches over a low obstacle, not a tall one
        name = f"{o.label or f'obstacle {i}'} ({_describe(o)})"
        if o.tall and o.signed_distance(target[None, :2])[0] <= 0:
            return f"target ({target[0]:.2f}, {target[1]:.2f}) lies inside {name}"
        for side, pose in feet.items():
            if o.clearance(pose, sole)[0] < 0:
                return f"the current {side} foot overlaps {name}"
    return ""


def _describe(o: Obstacle) -> str:
    if isinstance(o, DiscObstacle):
        return f"disc at ({o.x:.2f}, {o.y:.2f}), radius {o.radius:.2f} m"
    return f"polygon of {len(o.vertices)} vertices"
