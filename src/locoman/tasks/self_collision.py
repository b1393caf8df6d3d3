"""Robot self-collision avoidance: distances between convex hulls of the collision meshes.

Each body is the convex hull of every collision mesh of the URDF attached to one joint (a
conservative shape: fingers locked on the wrist become part of the hand), measured with coal
(GJK, EPA when they interpenetrate). Pairs are chosen without naming any joint: every two
bodies whose joints are neither the same nor parent and child, and that are apart by more than
``d_min`` at the reference posture (pairs that touch by design there are left out). For JVRC-1
this covers the arms against the torso, the pelvis, the thighs and the shins, knee against
knee, the two arms, and what a squatting reach brings together (torso and thighs, hands and
shins). Bounding capsules (vectorized) keep only the pairs closer than ``activation`` (their
bounding spheres first discard the pairs far apart, so that the capsule distance is computed
for the few left); each gives one row, the distance [m], linearized as
``d + n^T (J_p2 - J_p1) v >= d_min`` at the witness points p1, p2 with the unit normal n from
body 1 to body 2, from the world-frame joint Jacobians of the kinematics pass.
"""

from __future__ import annotations

import coal
import numpy as np
import pinocchio as pin

from locoman.robots import Robot
from locoman.robots.collision import collision_geometry, object_points
from locoman.tasks.base import MinimumTask
from locoman.tasks.capsules import fit_capsule
from locoman.tasks.self_collision_core import near_pairs, witness_jacobian
from locoman.tasks.state import AugmentedState

SPHERE_SLACK = 1e-6  # [m], the bounding-sphere test keeps pairs this much beyond activation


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
        # (b, 4, 2): the two capsule ends of each body in homogeneous joint coordinates
        ends = np.stack([self.capsule_a, self.capsule_b], axis=-1)
        self._ends = np.concatenate([ends, np.ones((len(capsules), 1, 2))], axis=1)
        # bounding spheres of the capsules: centre (in the joint frame) and radius [m]
        self._sphere_centre = np.concatenate(
            [(self.capsule_a + self.capsule_b) / 2, np.ones((len(capsules), 1))], axis=1
        )
        self._sphere_radius = (
            np.linalg.norm(self.capsule_b - self.capsule_a, axis=1) / 2 + self.capsule_radius
        )
        self._masks = _support_masks(robot.model, self._joint_ids)
        self.request = coal.DistanceRequest()
        self.request.gjk_tolerance = 1e-9
        self.result = coal.DistanceResult()
        self.pairs = self._select_pairs(robot.half_sitting() if reference is None else reference)
        # a pair whose bounding spheres are this far apart [m] gives no row
        self._pair_reach = self._sphere_radius[self.pairs].sum(axis=1) + self.activation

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
        bodies = self._bodies()
        d = np.array([self._distance(a, b, bodies)[0] for a, b in candidates])
        return candidates[d > self.minimum]

    def _bodies(self) -> list[pin.SE3]:
        """Placements of the bodies' joints in ``robot.data``."""
        oMi = list(self.robot.data.oMi)
        return [oMi[j] for j in self._joint_ids]

    def _distance(
        self, a: int, b: int, bodies: list[pin.SE3]
    ) -> tuple[float, np.ndarray, np.ndarray, np.ndarray]:
        """Distance between bodies a and b [m], witness points p1 on a and p2 on b in the
        world, unit normal from a to b; at the placements ``bodies`` (`_bodies`)."""
        result = self.result
        result.clear()
        d = coal.distance(
            self.shapes[a], bodies[a], self.shapes[b], bodies[b], self.request, result
        )
        return float(d), result.getNearestPoint1(), result.getNearestPoint2(), result.normal

    def active_pairs(self, bodies: list[pin.SE3] | None = None) -> np.ndarray:
        """(m, 2) pairs whose bounding capsules are closer than ``activation`` at the
        placements ``bodies`` (default: the configuration of ``robot.data``)."""
        bodies = self._bodies() if bodies is None else bodies
        H = np.array([M.homogeneous[:3] for M in bodies])  # (b, 3, 4)
        near = near_pairs(
            H,
            self._sphere_centre,
            self._ends,
            self.capsule_radius,
            self.pairs,
            self._pair_reach,
            self.activation,
            SPHERE_SLACK,
        )
        return self.pairs[near]

    def _rows(
        self, state: AugmentedState, n: int | None = None
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Distances (m,), their (m, n) Jacobian (the robot's nv columns, then zeros; n = nv
        when None) and the (m, 2) active pairs.

        A witness point p on a body moves at ``v + omega x p`` from the body's spatial velocity
        ``(v, omega)`` in the world frame (its joint's columns of the world-frame Jacobian of
        the kinematics pass, ``data.J``), so ``n . v_p = n^T J_v + (p x n)^T J_omega``.
        """
        bodies = self._bodies()
        pairs = self.active_pairs(bodies)
        m = len(pairs)
        n = state.nv if n is None else n
        values, points, normals = np.empty(m), np.empty((m, 2, 3)), np.empty((m, 3))
        for r, (a, b) in enumerate(pairs.tolist()):
            values[r], points[r, 0], points[r, 1], normals[r] = self._distance(a, b, bodies)
        J = witness_jacobian(points, normals, pairs, self._masks, self.robot.data.J, n)
        return values, J, pairs

    def distances(self, state: AugmentedState) -> dict[tuple[str, str], float]:
        """Distance of every active pair, by body names [m]."""
        values, _, pairs = self._rows(state)
        names = self.body_names
        return {(names[a], names[b]): float(d) for (a, b), d in zip(pairs, values, strict=True)}

    def evaluate(self, state: AugmentedState) -> tuple[np.ndarray, np.ndarray]:
        values, J, _ = self._rows(state, state.n)
        return values, J

    def _describe(self) -> str:
        return f"{len(self.pairs)} pairs of {len(self.joints)} bodies, {super()._describe()}"


def _support_masks(model: pin.Model, joints: list[int]) -> np.ndarray:
    """(b, nv) 1 where a velocity of the model moves the joint ``joints[i]`` (its supporting
    joints' columns of a Jacobian), else 0."""
    masks = np.zeros((len(joints), model.nv))
    for row, joint in enumerate(joints):
        for support in model.supports[joint]:
            idx, nv = model.joints[support].idx_v, model.joints[support].nv
            if support and nv:
                masks[row, idx : idx + nv] = 1.0
    return masks
