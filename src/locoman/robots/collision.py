"""Points of a URDF's collision shapes: mesh vertices, and primitives sampled on their surface.

Meshes give their vertices; boxes their 8 corners; spheres, cylinders and capsules points on
their surface (rings of ``RING`` points), enough for convex hulls, bounding capsules and the
lowest face of a foot.
"""

from __future__ import annotations

import coal
import numpy as np
import pinocchio as pin

from locoman.errors import RobotDescriptionError

RING = 16  # points on a circle of a sampled primitive


def _ring(radius: float, z: float) -> np.ndarray:
    a = np.linspace(0.0, 2.0 * np.pi, RING, endpoint=False)
    return np.column_stack([radius * np.cos(a), radius * np.sin(a), np.full(RING, z)])


def _sphere(radius: float) -> np.ndarray:
    rings = [_ring(radius * np.cos(e), radius * np.sin(e)) for e in np.linspace(-1.2, 1.2, 5)]
    return np.vstack([*rings, [[0.0, 0.0, radius], [0.0, 0.0, -radius]]])


def shape_points(shape: object) -> np.ndarray:
    """(n, 3) points of one coal shape in its own frame [m]; RobotDescriptionError for a kind
    of shape that is neither a mesh nor a box, sphere, cylinder or capsule."""
    if hasattr(shape, "vertices"):
        return np.asarray(shape.vertices(), dtype=float)
    if isinstance(shape, coal.Box):
        half = np.asarray(shape.halfSide, dtype=float)
        signs = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)])
        return signs * half
    if isinstance(shape, coal.Sphere):
        return _sphere(float(shape.radius))
    if isinstance(shape, coal.Cylinder):
        r, h = float(shape.radius), float(shape.halfLength)
        return np.vstack([_ring(r, -h), _ring(r, h)])
    if isinstance(shape, coal.Capsule):
        r, h = float(shape.radius), float(shape.halfLength)
        cap = _sphere(r)
        return np.vstack([cap - np.array([0.0, 0.0, h]), cap + np.array([0.0, 0.0, h])])
    raise RobotDescriptionError(
        f"collision shape {type(shape).__name__} is not supported: "
        "meshes, boxes, spheres, cylinders and capsules are"
    )


def collision_geometry(model: pin.Model, urdf: str, package_dirs: list[str]) -> pin.GeometryModel:
    """The URDF's collision geometry attached to ``model``; RobotDescriptionError naming the
    URDF and the mesh that cannot be read."""
    try:
        return pin.buildGeomFromUrdf(
            model, urdf, pin.GeometryType.COLLISION, package_dirs=package_dirs
        )
    except (RuntimeError, ValueError) as e:
        raise RobotDescriptionError(f"cannot read the collision geometry of {urdf}: {e}") from e


def object_points(obj: pin.GeometryObject) -> np.ndarray:
    """(n, 3) points of a geometry object in the frame of its parent joint [m]."""
    points = shape_points(obj.geometry) * np.asarray(obj.meshScale)
    M = obj.placement
    return points @ np.asarray(M.rotation).T + np.asarray(M.translation)
