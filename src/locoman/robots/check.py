"""`locoman robot check`: what is wrong with a loaded profile, and a drawing of the robot.

Problems looked for, at half-sitting: a sole frame not flat, or on a parent frame that is not
flat itself (an outside checker reads the sole through its parent); the CoM not inside the
support polygon by `COM_MARGIN`; joints outside their limits; a camera whose optical axis
(z) does not look forward; the two palms or the two cameras mirrored badly across the
sagittal plane. `locoman robot check` adds the walk's stances that leave a leg joint too
little room (`locoman.robots.stances`).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin

from locoman.robots.description import SIDES
from locoman.robots.robot import Robot

COM_MARGIN = 0.01  # [m], the least distance of the CoM inside the support polygon
FLAT = 1e-4  # [rad], a sole frame tilted more than this is not flat
MIRROR = 0.01  # [m], how far a left frame may be from the mirror of the right one


def sole_rectangle(robot: Robot, q: np.ndarray, side: str) -> np.ndarray:
    """(4, 3) world corners of a sole rectangle at ``q`` [m]."""
    M = robot.frame_placement(robot.sole_frame(side), q)
    local = np.column_stack([robot.description.sole.corners(), np.zeros(4)])
    return local @ M.rotation.T + M.translation


def _com_margin(robot: Robot, q: np.ndarray) -> float:
    """Signed distance of the CoM projection inside the hull of both soles [m]."""
    from scipy.spatial import ConvexHull

    points = np.vstack([sole_rectangle(robot, q, s)[:, :2] for s in SIDES])
    hull = ConvexHull(points)
    com = robot.com(q)[:2]
    return float(np.min(-(hull.equations[:, :2] @ com + hull.equations[:, 2])))


def problems(robot: Robot) -> list[str]:
    """One line per problem of the robot's profile at half-sitting (none: an empty list)."""
    q = robot.half_sitting()
    out = []
    for side in SIDES:
        sole = robot.frame_placement(robot.sole_frame(side), q)
        tilt = float(np.arccos(np.clip(sole.rotation[2, 2], -1.0, 1.0)))
        if tilt > FLAT:
            out.append(
                f"the {side} sole frame is tilted {np.degrees(tilt):.2f} deg at half-sitting"
            )
        parent = robot.description.frames[robot.sole_frame(side)].parent
        if any(abs(a) > FLAT for a in robot.description.frames[robot.sole_frame(side)].rpy):
            out.append(
                f"the {side} sole frame turns away from its parent {parent!r}: outside checkers "
                "that read the sole through its parent see it tilted"
            )
    margin = _com_margin(robot, q)
    if margin < COM_MARGIN:
        out.append(
            f"the CoM is {margin * 100:.1f} cm inside the feet (less than {COM_MARGIN * 100:.0f})"
        )
    joints = q[7:]
    outside = [
        n
        for n, v, lo, hi in zip(
            robot.actuated_joint_names, joints, robot.lower_limits, robot.upper_limits, strict=True
        )
        if not lo - 1e-9 <= v <= hi + 1e-9
    ]
    if outside:
        out.append(f"half-sitting is outside the joint limits of {', '.join(outside)}")
    for frame in ("left_camera", "right_camera"):
        axis = robot.frame_placement(frame, q).rotation[:, 2]
        if axis[0] < 0.5:
            out.append(f"{frame} does not look forward: its z axis is {np.round(axis, 2).tolist()}")
    for pair in (("left_palm", "right_palm"), ("left_camera", "right_camera")):
        a, b = (robot.frame_placement(f, q).translation for f in pair)
        if np.linalg.norm(a - b * [1, -1, 1]) > MIRROR:
            out.append(f"{pair[0]} and {pair[1]} are not mirrors of each other across y = 0")
    return out


def draw(robot: Robot, path: str | Path) -> Path:
    """A PNG of the robot at half-sitting, front and side views: links as segments between
    joints, the operational frames as axes, the sole rectangles, the CoM."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    q = robot.half_sitting()
    model, data = robot.model, robot.data
    pin.framesForwardKinematics(model, data, q)
    fig, axes = plt.subplots(1, 2, figsize=(10, 7))
    length = 0.1 * float(robot.com(q)[2])
    for ax, (i, j, title) in zip(
        axes, ((1, 2, "front (y, z)"), (0, 2, "side (x, z)")), strict=True
    ):
        for k in range(2, model.njoints):
            a = data.oMi[int(model.parents[k])].translation
            b = data.oMi[k].translation
            ax.plot([a[i], b[i]], [a[j], b[j]], color="0.4", lw=2)
        for name in robot.description.frames:
            M = data.oMf[robot.frame_id(name)]
            for c, colour in enumerate("rgb"):
                tip = M.translation + length * M.rotation[:, c]
                ax.plot([M.translation[i], tip[i]], [M.translation[j], tip[j]], colour, lw=1)
            ax.annotate(name, (M.translation[i], M.translation[j]), fontsize=7)
        for side in SIDES:
            corners = sole_rectangle(robot, q, side)
            loop = np.vstack([corners, corners[:1]])
            ax.plot(loop[:, i], loop[:, j], "m", lw=2)
        com = robot.com(q)
        ax.plot(com[i], com[j], "ko")
        ax.plot(com[i], 0.0, "kx")
        ax.set_title(title)
        ax.set_aspect("equal")
        ax.grid(True, alpha=0.3)
    fig.suptitle(f"{robot.description.name} at half-sitting ({robot.mass:.1f} kg)")
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path
