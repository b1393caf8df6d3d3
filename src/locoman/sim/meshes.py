"""Visual meshes of a robot, read from its URDF through Pinocchio's geometry model (coal's
mesh loader, which reads the DAE files MuJoCo's own importer cannot)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from locoman.errors import SimulationError
from locoman.robots import Robot


@dataclass(frozen=True)
class VisualMesh:
    """One triangle mesh attached to a joint of the reduced model.

    Attributes:
        name: unique name (the URDF link name with an index).
        joint: index of the joint of the reduced Pinocchio model that carries it.
        vertices: (n, 3) vertices in the joint frame [m] (placement and scale applied).
        faces: (m, 3) vertex indices of the triangles.
        rgba: colour from the URDF material.
        path: the mesh file it was read from.
    """

    name: str
    joint: int
    vertices: np.ndarray
    faces: np.ndarray
    rgba: tuple[float, float, float, float]
    path: str


def visual_meshes(robot: Robot) -> list[VisualMesh]:
    """The visual meshes of the robot's URDF, expressed in the frames of the reduced model's
    joints (meshes of locked links, e.g. fingers, go to the joint that carries them)."""
    urdf = str(robot.description.resolve_urdf())
    try:
        geom = pin.buildGeomFromUrdf(
            robot.model,
            urdf,
            pin.GeometryType.VISUAL,
            package_dirs=robot.description.package_dirs(),
        )
    except (RuntimeError, ValueError) as e:
        raise SimulationError(f"cannot load the visual meshes of {urdf}: {e}") from e
    meshes = []
    for obj in geom.geometryObjects:
        shape = obj.geometry
        if not hasattr(shape, "tri_indices"):
            continue  # primitives in the URDF's visuals are not converted
        local = np.asarray(shape.vertices(), dtype=float)
        M = obj.placement
        vertices = local @ np.asarray(M.rotation).T + np.asarray(M.translation)
        faces = np.array(
            [[t[0], t[1], t[2]] for t in (shape.tri_indices(i) for i in range(shape.num_tris))],
            dtype=np.int32,
        )
        meshes.append(
            VisualMesh(
                name=str(obj.name),
                joint=int(obj.parentJoint),
                vertices=vertices,
                faces=faces,
                rgba=tuple(float(c) for c in obj.meshColor),  # type: ignore[arg-type]
                path=str(obj.meshPath),
            )
        )
    return meshes
