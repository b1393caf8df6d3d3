"""Collision primitives fitted to a link's mesh: the smaller of an oriented box and a capsule
that both enclose every vertex."""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from locoman.sim._spec import quat_wxyz


@dataclass(frozen=True)
class Primitive:
    """A MuJoCo primitive geom in its body's frame.

    Attributes:
        type: ``mjGEOM_BOX``, ``mjGEOM_CAPSULE`` or ``mjGEOM_SPHERE``.
        size: MuJoCo ``size`` (box half extents; capsule radius, half length; sphere radius) [m].
        pos: centre in the body frame [m].
        quat: orientation in the body frame, w x y z (a capsule's axis is its local z).
    """

    type: mujoco.mjtGeom
    size: tuple[float, float, float]
    pos: tuple[float, float, float]
    quat: tuple[float, float, float, float]

    @property
    def volume(self) -> float:
        """Enclosed volume [m^3]."""
        if self.type == mujoco.mjtGeom.mjGEOM_BOX:
            return 8.0 * self.size[0] * self.size[1] * self.size[2]
        r, h = self.size[0], self.size[1] if self.type == mujoco.mjtGeom.mjGEOM_CAPSULE else 0.0
        return math.pi * r * r * 2.0 * h + 4.0 / 3.0 * math.pi * r**3


def fit_primitive(vertices: np.ndarray) -> Primitive:
    """The smallest-volume box or capsule along the principal axes of ``vertices`` (n, 3) [m]
    that contains them all."""
    pts = np.asarray(vertices, dtype=float)
    centre = pts.mean(axis=0)
    _, _, Vt = np.linalg.svd(pts - centre, full_matrices=False)
    R = Vt.T  # columns: principal axes, longest first
    if np.linalg.det(R) < 0:
        R[:, 2] *= -1.0
    local = (pts - centre) @ R
    lo, hi = local.min(axis=0), local.max(axis=0)
    half = (hi - lo) / 2.0
    box_centre = centre + R @ ((hi + lo) / 2.0)
    box = Primitive(
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=(float(half[0]), float(half[1]), float(half[2])),
        pos=tuple(float(c) for c in box_centre),  # type: ignore[arg-type]
        quat=quat_wxyz(R),
    )
    # capsule along the longest axis: the radius encloses every vertex around that axis, the
    # segment is the shortest one whose caps still enclose the vertices near its ends
    axis_offset = (hi[1:] + lo[1:]) / 2.0
    rho = np.linalg.norm(local[:, 1:] - axis_offset, axis=1)
    radius = float(rho.max())
    t = np.abs(local[:, 0] - (hi[0] + lo[0]) / 2.0)
    half_length = max(0.0, float(np.max(t - np.sqrt(np.maximum(radius**2 - rho**2, 0.0)))))
    mid = centre + R @ np.array([(hi[0] + lo[0]) / 2.0, *axis_offset])
    R_capsule = np.column_stack([R[:, 1], R[:, 2], R[:, 0]])  # local z along the long axis
    capsule = Primitive(
        type=mujoco.mjtGeom.mjGEOM_CAPSULE if half_length > 0 else mujoco.mjtGeom.mjGEOM_SPHERE,
        size=(radius, half_length, 0.0),
        pos=tuple(float(c) for c in mid),  # type: ignore[arg-type]
        quat=quat_wxyz(R_capsule),
    )
    return capsule if capsule.volume < box.volume else box
