"""The robot as PlaCo's `HumanoidRobot`, for the PlaCo contenders of ``locoman bench``.

PlaCo loads its own model from a URDF; locoman's operational frames are not in the URDF (they
are added to the Pinocchio model), so they are written into it as links fixed to their parent
links, under their own names (``left_sole``, ``right_palm``, ``gaze``, ...), with the frames
PlaCo's humanoid needs: ``left_foot`` and ``right_foot`` at the sole centres and ``trunk`` on the
free flyer's body. Meshes are left out. PlaCo's model keeps every URDF joint: the joints
locoman locks (the fingers) are in it too, at their URDF neutral values.
"""

from __future__ import annotations

import re
import tempfile
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import pinocchio as pin

from locoman.robots import SIDES, Robot


def placo_humanoid(robot: Robot) -> Any:
    """``robot`` as a `placo.HumanoidRobot` (frames: `placo_urdf`). Raises ImportError without
    placo."""
    import placo

    with tempfile.TemporaryDirectory() as folder:
        urdf = Path(folder) / "robot.urdf"
        urdf.write_text(placo_urdf(robot))
        return placo.HumanoidRobot(str(urdf), 0)


def placo_urdf(robot: Robot) -> str:
    """The robot's URDF without meshes, with the description's frames as fixed links of their
    own names, and PlaCo's humanoid frames: ``left_foot`` and ``right_foot`` at the sole
    centres, ``trunk`` on the free flyer's body."""
    text = Path(robot.description.resolve_urdf()).read_text()
    text = re.sub(r"<visual>.*?</visual>|<collision>.*?</collision>", "", text, flags=re.S)
    frames = robot.description.frames
    fixed = {name: (spec.parent, spec.translation, spec.rpy) for name, spec in frames.items()}
    for side in SIDES:
        sole = frames[robot.sole_frame(side)]
        fixed[f"{side}_foot"] = (sole.parent, sole.translation, sole.rpy)
    body = pin.FrameType.BODY
    root = next(f.name for f in robot.model.frames if f.parentJoint == 1 and f.type == body)
    fixed["trunk"] = (root, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0))
    links = [
        f'<link name="{name}"/><joint name="{name}_fixed" type="fixed">'
        f'<parent link="{parent}"/><child link="{name}"/>'
        f'<origin xyz="{_words(xyz)}" rpy="{_words(rpy)}"/></joint>'
        for name, (parent, xyz, rpy) in fixed.items()
    ]
    return text.replace("</robot>", "\n".join(links) + "\n</robot>")


def _words(values: Sequence[float]) -> str:
    """``values`` as URDF writes a vector: numbers separated by spaces."""
    return " ".join(str(float(v)) for v in values)
