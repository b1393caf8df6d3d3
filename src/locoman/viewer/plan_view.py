"""A plan drawn in the viser scene: numbered footprints, the final posture as a ghost, the CoM,
its ground projection and the final support polygon.

Left footprints are blue, right ones red; the two current feet are drawn flat and unnumbered,
the planned steps numbered from 1, the locked step (the one the swing foot is heading to)
outlined in yellow. A refused replan leaves the last safe plan drawn, greyed (`PlanView.draw`
with ``safe=False``).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import viser
from scipy.spatial import ConvexHull

from locoman.geometry import Footstep
from locoman.planning import Plan
from locoman.robots import Robot
from locoman.robots.description import SoleGeometry
from locoman.sim.meshes import VisualMesh
from locoman.tasks.footprint import sole_corners, world_corners
from locoman.viewer.robot_view import RobotView

SIDE_COLOURS = {"left": (40, 110, 230), "right": (220, 50, 50)}
STALE_COLOUR = (150, 150, 150)
LOCKED_COLOUR = (250, 200, 0)
GHOST_COLOUR = (120, 200, 255)
COM_COLOUR = (30, 200, 90)
SOLE_THICKNESS = 0.008  # [m]


class PlanView:
    """The scene nodes of one plan under ``/plan``, redrawn by `draw`.

    Args:
        scene: the viser scene.
        robot: the robot (the ghost's meshes, the soles' size).
        meshes: its visual meshes (shared with the robot's own view).
        ghost_opacity: opacity of the final posture (0, 1].
    """

    def __init__(
        self,
        scene: viser.SceneApi,
        robot: Robot,
        meshes: list[VisualMesh],
        *,
        ghost_opacity: float = 0.35,
    ):
        self.scene = scene
        self.sole: SoleGeometry = robot.description.sole
        self.ghost = RobotView(
            scene, robot, "/plan/ghost", meshes=meshes, opacity=ghost_opacity, color=GHOST_COLOUR
        )
        self.ghost.set_visible(False)
        self._nodes: list[viser.SceneNodeHandle] = []
        self.footprints: list[Footstep] = []
        self.safe = True

    def draw(self, plan: Plan, *, locked: int = 0, safe: bool = True) -> None:
        """Draw ``plan``: its footprints (the first ``locked`` planned ones marked), its final
        posture, CoM and support polygon; ``safe`` False greys them (the last safe plan kept
        after a refusal)."""
        scene = self.scene
        self._draw_footprints(plan.footsteps, locked=locked, safe=safe)
        self.ghost.show(plan.final_q)
        self.ghost.set_visible(True)
        com = np.asarray(plan.com, dtype=float)
        ground = np.array([com[0], com[1], 0.002])
        self._nodes += [
            scene.add_icosphere("/plan/com", radius=0.03, color=COM_COLOUR, position=com),
            scene.add_icosphere("/plan/com_ground", radius=0.02, color=COM_COLOUR, position=ground),
            scene.add_line_segments(
                "/plan/com_line", np.array([[com, ground]]), COM_COLOUR, thickness=0.005
            ),
        ]
        if not safe:
            self._nodes.append(
                scene.add_label(
                    "/plan/stale",
                    "last safe plan",
                    position=(com[0], com[1], 0.25),
                    anchor="center-center",
                )
            )

    def draw_footsteps(self, footsteps: Sequence[Footstep], *, locked: int = 0) -> None:
        """Draw footsteps alone (the feet's, then the steps, the first ``locked`` marked) and
        their final support polygon, the ghost left as it is: a walk's between its replans
        (its steps landing) or a run's executed steps."""
        if list(footsteps) != self.footprints or not self.safe:  # redraw only what changed
            self._draw_footprints(footsteps, locked=locked, safe=True)

    def _draw_footprints(self, footsteps: Sequence[Footstep], *, locked: int, safe: bool) -> None:
        for node in self._nodes:
            node.remove()
        self._nodes = []
        self.footprints = list(footsteps)
        self.safe = safe
        for j, f in enumerate(self.footprints):
            self._footprint(j, f, locked=2 <= j < 2 + locked, safe=safe)
        self._nodes.append(self._support_polygon(self.footprints[-2:]))

    def _footprint(self, j: int, f: Footstep, *, locked: bool, safe: bool) -> None:
        scene, sole = self.scene, self.sole
        colour = SIDE_COLOURS[f.side] if safe else STALE_COLOUR
        current = j < 2
        pose = dict(position=(f.x, f.y, SOLE_THICKNESS / 2), wxyz=_yaw_wxyz(f.yaw))
        name = f"/plan/footprints/{j}"
        self._nodes.append(
            scene.add_box(
                name,
                color=colour,
                dimensions=(sole.length, sole.width, SOLE_THICKNESS),
                opacity=0.45 if current else 0.85,
                **pose,  # type: ignore[arg-type]
            )
        )
        if locked:
            self._nodes.append(
                scene.add_box(
                    f"{name}_locked",
                    color=LOCKED_COLOUR,
                    dimensions=(sole.length + 0.02, sole.width + 0.02, SOLE_THICKNESS * 1.5),
                    wireframe=True,
                    **pose,  # type: ignore[arg-type]
                )
            )
        if not current:
            text = f"{j - 1} locked" if locked else str(j - 1)
            self._nodes.append(
                scene.add_label(
                    f"{name}_label", text, position=(f.x, f.y, 0.03), anchor="center-center"
                )
            )

    def _support_polygon(self, stance: list[Footstep]) -> viser.SceneNodeHandle:
        """The convex hull of the final two soles, a closed line just above the ground."""
        local = sole_corners(self.sole)
        points = np.vstack([world_corners(np.array([f.x, f.y, f.yaw]), local) for f in stance])
        hull = points[ConvexHull(points).vertices]
        ring = np.column_stack([hull, np.full(len(hull), 0.012)])
        segments = np.stack([ring, np.roll(ring, -1, axis=0)], axis=1)
        return self.scene.add_line_segments(
            "/plan/support_polygon", segments, COM_COLOUR, thickness=0.006
        )


def _yaw_wxyz(yaw: float) -> tuple[float, float, float, float]:
    """Unit quaternion (w, x, y, z) of a rotation by ``yaw`` [rad] about z."""
    return (float(np.cos(yaw / 2)), 0.0, 0.0, float(np.sin(yaw / 2)))
