"""Robot self-collision avoidance: distances between convex hulls of the collision meshes.

Each body is the convex hull of every collision mesh of the URDF attached to one joint (a
conservative shape: fingers locked on the wrist become part of the hand), measured with coal
(GJK, EPA when they interpenetrate). Pairs are chosen without naming any joint: every two
bodies whose joints are neither the same nor parent and child, and that are apart by more than
``d_min`` at the reference posture (pairs that touch by design there are left out). For JVRC-1
this covers the arms against the torso, the pelvis, the thighs and the shins, knee against
knee, the two arms, and what a squatting reach brings together (torso and thighs, hands and
shins). Bounding capsules (vectorized) keep only the pairs closer than ``activation``; each
gives one row, the distance [m], linearized as ``d + n^T (J_p2 - J_p1) v >= d_min`` at the
witness points p1, p2 with the unit normal n from body 1 to body 2.
"""

from __future__ import annotations

import coal
import numpy as np
import pinocchio as pin

from locoman.robots import Robot
from locoman.robots.collision import collision_geometry, object_points
from locoman.tasks.base import MinimumTask
from locoman.tasks.capsules import fit_capsule, segment_distances
from locoman.tasks.state import AugmentedState


def _joint_point_clouds(robot: Robot) -> dict[int, np.ndarray]:
    """Vertices of the URDF's collision meshes, gathered per joint of ``robot.model``, in the
    joint frame [m]."""
    desc = robot.description
    geometry = collision_geometry(robot.model, str(desc.resolve_urdf()), desc.package_dirs())
    clouds: dict[int, list[np.ndarray]] = {}
    for obj in geometry.geometryObjects:
        clouds.setdefault(int(obj.parentJoint), []).append(object_points(obj))
    return {j: np.vstack(p) for j, p in sorted(clouds.items())}


def _convex_hull(points: np.ndarray) -> coal.ConvexBase:
    """coal convex hull of points (m, 3)."""
    vertices = coal.StdVec_Vec3s()
    for p in points:
        vertices.append(p)
    return coal.Convex.convexHull(vertices, False, None)


class SelfCollisionTask(MinimumTask):
    """Inequality task: distance of every active pair of bodies >= ``d_min`` [m].

    Args:
        robot: the robot (the collision meshes of its URDF are loaded onto ``robot.model``).
        d_min: minimal distance between two bodies [m].
        activation: pairs whose bounding capsules are farther apart give no row [m].
        reference: posture at which touching pairs are excluded (half-sitting when None).
    """

    name = "self_collision"
    what = "self-collision d_min"

    def __init__(
        self,
        robot: Robot,
        *,
        d_min: float = 0.01,
        activation: float = 0.05,
        reference: np.ndarray | None = None,
    ):
        self.robot = robot
        self.set_target(d_min)
        self.activation = float(activation)
        clouds = _joint_point_clouds(robot)
        self.joints = np.array(list(clouds), dtype=int)
        self._joint_ids = [int(j) for j in self.joints]
        self.shapes = [_convex_hull(p) for p in clouds.values()]
        capsules = [fit_capsule(p) for p in clouds.values()]
        self.capsule_a = np.array([c[0] for c in capsules])
        self.capsule_b = np.array([c[1] for c in capsules])
        self.capsule_radius = np.array([c[2] for c in capsules])
        self.request = coal.DistanceRequest()
        self.request.gjk_tolerance = 1e-9
        self.result = coal.DistanceResult()
        self.pairs = self._select_pairs(robot.half_sitting() if reference is None else reference)

    @property
    def body_names(self) -> list[str]:
        """Name of each body: the name of its joint."""
        return [str(self.robot.model.names[int(j)]) for j in self.joints]

    def _select_pairs(self, q_ref: np.ndarray) -> np.ndarray:
        parents = np.asarray(self.robot.model.parents)
        i, j = np.triu_indices(len(self.joints), 1)
        ji, jj = self.joints[i], self.joints[j]
        keep = (parents[ji] != jj) & (parents[jj] != ji)
        candidates = np.column_stack([i[keep], j[keep]])
        pin.forwardKinematics(self.robot.model, self.robot.data, q_ref)
        d = np.array([self._distance(a, b)[0] for a, b in candidates])
        return candidates[d > self.minimum]

    def _distance(self, a: int, b: int) -> tuple[float, np.ndarray, np.ndarray, np.ndarray]:
        """Distance between bodies a and b [m], witness points p1 on a and p2 on b in the
        world, unit normal from a to b; from the joint placements in ``robot.data``. The
        arrays are the result's own: copy them before the next call."""
        a, b = int(a), int(b)
        oMi, joints = self.robot.data.oMi, self._joint_ids
        self.result.clear()
        result = self.result
        d = coal.distance(
            self.shapes[a], oMi[joints[a]], self.shapes[b], oMi[joints[b]], self.request, result
        )
        return float(d), result.getNearestPoint1(), result.getNearestPoint2(), result.normal

    def _placements(self) -> tuple[np.ndarray, np.ndarray]:
        """Rotations (b, 3, 3) and translations (b, 3) of the bodies' joints in ``robot.data``."""
        oMi = self.robot.data.oMi
        frames = [oMi[j] for j in self._joint_ids]
        return np.array([M.rotation for M in frames]), np.array([M.translation for M in frames])

    def active_pairs(self) -> np.ndarray:
        """(m, 2) pairs whose bounding capsules are closer than ``activation`` at the
        configuration of ``robot.data``."""
        R, t = self._placements()
        a_world = np.einsum("nij,nj->ni", R, self.capsule_a) + t
        b_world = np.einsum("nij,nj->ni", R, self.capsule_b) + t
        i, j = self.pairs[:, 0], self.pairs[:, 1]
        gap = segment_distances(a_world[i], b_world[i], a_world[j], b_world[j])
        gap -= self.capsule_radius[i] + self.capsule_radius[j]
        return self.pairs[gap < self.activation]

    def _rows(self, state: AugmentedState) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Distances (m,), their (m, nv) Jacobian and the (m, 2) active pairs.

        A witness point p on body b moves at ``v_o + omega x (p - o)`` (o its joint's origin),
        so ``n . v_p = n^T J_v + ((p - o) x n)^T J_omega``.
        """
        pairs = self.active_pairs()
        m = len(pairs)
        values, points, normals = np.empty(m), np.empty((m, 2, 3)), np.empty((m, 3))
        for r, (a, b) in enumerate(pairs.tolist()):
            values[r], points[r, 0], points[r, 1], normals[r] = self._distance(a, b)
        J = np.zeros((m, state.nv))
        if m:
            bodies, inverse = np.unique(pairs, return_inverse=True)
            inverse = inverse.reshape(m, 2)
            J_bodies = np.array([state.joint_jacobian(int(self.joints[b])) for b in bodies])
            origins = np.array(
                [self.robot.data.oMi[int(self.joints[b])].translation for b in bodies]
            )
            for side, sign in ((0, -1.0), (1, 1.0)):
                Jb = J_bodies[inverse[:, side]]  # (m, 6, nv)
                arm = points[:, side] - origins[inverse[:, side]]
                weights = np.concatenate([normals, _cross(arm, normals)], axis=1)  # (m, 6)
                J += sign * np.matmul(weights[:, None, :], Jb)[:, 0]
        return values, J, pairs

    def distances(self, state: AugmentedState) -> dict[tuple[str, str], float]:
        """Distance of every active pair, by body names [m]."""
        values, _, pairs = self._rows(state)
        names = self.body_names
        return {(names[a], names[b]): float(d) for (a, b), d in zip(pairs, values, strict=True)}

    def evaluate(self, state: AugmentedState) -> tuple[np.ndarray, np.ndarray]:
        values, J, _ = self._rows(state)
        return values, state.augment(J)

    def _describe(self) -> str:
        return f"{len(self.pairs)} pairs of {len(self.joints)} bodies, {super()._describe()}"


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise cross products of (m, 3) arrays (`np.cross` without its generic overhead)."""
    i, j = [1, 2, 0], [2, 0, 1]
    return a[:, i] * b[:, j] - a[:, j] * b[:, i]
