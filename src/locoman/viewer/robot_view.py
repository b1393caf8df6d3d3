"""A robot drawn in the viser scene from its URDF's visual meshes, posed at a configuration.

The meshes are sent once, each under a frame node of the joint that carries it
(``ROOT/joint_J/MESH``); `RobotView.show` then moves only those frames (one pose per joint),
so a new configuration costs a few hundred bytes on the websocket.
"""

from __future__ import annotations

import re

import numpy as np
import pinocchio as pin
import viser

from locoman.robots import Robot
from locoman.sim.meshes import VisualMesh, visual_meshes


class RobotView:
    """The visual meshes of ``robot`` under the scene node ``root``.

    Args:
        scene: the viser scene to draw into.
        robot: the robot (its reduced model poses the meshes).
        root: scene node name, e.g. ``/robot``.
        meshes: the visual meshes (`visual_meshes` of ``robot`` when None).
        opacity: None for opaque, else in (0, 1] (a ghost).
        color: one RGB colour [0-255] for every mesh, or None for the URDF's colours.
    """

    def __init__(
        self,
        scene: viser.SceneApi,
        robot: Robot,
        root: str,
        *,
        meshes: list[VisualMesh] | None = None,
        opacity: float | None = None,
        color: tuple[int, int, int] | None = None,
    ):
        self.robot = robot
        self.root = root
        self.data = robot.model.createData()
        meshes = visual_meshes(robot) if meshes is None else meshes
        self.joints = sorted({m.joint for m in meshes})
        self.frames = {
            j: scene.add_frame(f"{root}/joint_{j}", show_axes=False) for j in self.joints
        }
        self.meshes: list[viser.MeshHandle] = []
        for m in meshes:
            r, g, b = (round(255 * c) for c in m.rgba[:3])
            rgb = (r, g, b) if color is None else color
            self.meshes.append(
                scene.add_mesh_simple(
                    f"{root}/joint_{m.joint}/{_node_name(m.name)}",
                    m.vertices,
                    m.faces,
                    color=rgb,
                    opacity=opacity,
                    cast_shadow=opacity is None,
                )
            )
        self.q = robot.half_sitting()
        self.show(self.q)

    @property
    def mesh_names(self) -> list[str]:
        """Scene names of the meshes sent."""
        return [h.name for h in self.meshes]

    def show(self, q: np.ndarray) -> None:
        """Pose the meshes at configuration ``q`` (nq,) of the reduced model."""
        self.q = np.array(q, dtype=float)
        pin.forwardKinematics(self.robot.model, self.data, self.q)
        for j, frame in self.frames.items():
            M = self.data.oMi[j]
            frame.position = np.asarray(M.translation)
            frame.wxyz = _wxyz(np.asarray(M.rotation))

    def set_visible(self, visible: bool) -> None:
        """Show or hide every mesh."""
        for frame in self.frames.values():
            frame.visible = visible


def _wxyz(R: np.ndarray) -> np.ndarray:
    """Unit quaternion (w, x, y, z) of the rotation matrix ``R``."""
    q = pin.Quaternion(R)
    return np.array([q.w, q.x, q.y, q.z])


def _node_name(name: str) -> str:
    """A scene-tree-safe node name (no slashes or spaces)."""
    return re.sub(r"[^A-Za-z0-9_.-]", "_", name)
