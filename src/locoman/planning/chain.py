"""The virtual footstep chain: footprint poses as an SE(2) chain, with analytic Jacobians.

Footprint 0 is the current support foot (fixed); link j (j = 1..k) holds ``(dx_j, dy_j,
dyaw_j)``, the pose of footprint j in the frame of footprint j-1 [m, m, rad]; sides alternate.
Footsteps are numbered as in a plan: row 0 is the other current foot (fixed), row 1 footprint 0,
row 1 + j footprint j. With k links the final stance is rows k and k + 1.
"""

from __future__ import annotations

import math

import numpy as np

from locoman.compiled import compiled
from locoman.geometry import other_side, relative


@compiled
def _poses(support: np.ndarray, other: np.ndarray, links: np.ndarray) -> np.ndarray:
    """`FootstepChain.footsteps` from the (3,) ``support`` and ``other`` feet and (k, 3)
    ``links`` (compiled: k is small)."""
    k = links.shape[0]
    poses = np.empty((k + 2, 3))
    poses[0] = other
    x, y, yaw = support[0], support[1], support[2]
    poses[1, 0], poses[1, 1], poses[1, 2] = x, y, yaw
    for j in range(k):
        dx, dy, dyaw = links[j, 0], links[j, 1], links[j, 2]
        c, s = math.cos(yaw), math.sin(yaw)
        x, y, yaw = x + c * dx - s * dy, y + s * dx + c * dy, yaw + dyaw
        poses[j + 2, 0], poses[j + 2, 1], poses[j + 2, 2] = x, y, yaw
    return poses


@compiled
def _end_jacobian(footsteps: np.ndarray) -> np.ndarray:
    """`FootstepChain.end_jacobian` (compiled): link i (footprint i, footstep row i + 1) moves
    the end by ``R(yaw_{i-1})`` and, through its dyaw, by ``S2 (p_end - p_i)``."""
    k = footsteps.shape[0] - 2
    x_end, y_end = footsteps[k + 1, 0], footsteps[k + 1, 1]
    J = np.zeros((3, 3 * k))
    for i in range(k):
        yaw, x, y = footsteps[i + 1, 2], footsteps[i + 2, 0], footsteps[i + 2, 1]
        c, s = math.cos(yaw), math.sin(yaw)
        J[0, 3 * i], J[0, 3 * i + 1], J[0, 3 * i + 2] = c, -s, -(y_end - y)
        J[1, 3 * i], J[1, 3 * i + 1], J[1, 3 * i + 2] = s, c, x_end - x
        J[2, 3 * i + 2] = 1.0
    return J


@compiled
def _jacobians(footsteps: np.ndarray) -> np.ndarray:
    """`FootstepChain.jacobians` (compiled): link i moves every footprint j >= i, footstep row
    j + 1, by ``R(yaw_{i-1})`` and, through its dyaw, by ``S2 (p_j - p_i)``."""
    k = footsteps.shape[0] - 2
    J = np.zeros((k + 2, 3, 3 * k))
    for i in range(k):
        yaw, x, y = footsteps[i + 1, 2], footsteps[i + 2, 0], footsteps[i + 2, 1]
        c, s = math.cos(yaw), math.sin(yaw)
        for row in range(i + 2, k + 2):
            J[row, 0, 3 * i], J[row, 0, 3 * i + 1] = c, -s
            J[row, 1, 3 * i], J[row, 1, 3 * i + 1] = s, c
            J[row, 0, 3 * i + 2] = -(footsteps[row, 1] - y)
            J[row, 1, 3 * i + 2] = footsteps[row, 0] - x
            J[row, 2, 3 * i + 2] = 1.0
    return J


@compiled
def _links(support: np.ndarray, poses: np.ndarray) -> np.ndarray:
    """`FootstepChain.links_from_footsteps` from the (3,) ``support`` foot and (k, 3)
    ``poses`` (compiled): each pose in the frame of the one before, the yaw wrapped."""
    k = poses.shape[0]
    links = np.empty(3 * k)
    px, py, pyaw = support[0], support[1], support[2]
    for j in range(k):
        x, y, yaw = poses[j, 0], poses[j, 1], poses[j, 2]
        c, s = math.cos(pyaw), math.sin(pyaw)
        dx, dy = x - px, y - py
        links[3 * j] = c * dx + s * dy
        links[3 * j + 1] = -s * dx + c * dy
        links[3 * j + 2] = (yaw - pyaw + math.pi) % (2 * math.pi) - math.pi
        px, py, pyaw = x, y, yaw
    return links


class FootstepChain:
    """The root of the chain (the two current feet) and the maps from links to footprints.

    Args:
        support: (3,) pose of the current support foot, footprint 0 [m, m, rad].
        other: (3,) pose of the other current foot [m, m, rad].
        support_side: side of the support foot.
    """

    def __init__(self, *, support: np.ndarray, other: np.ndarray, support_side: str):
        self.support = np.asarray(support, dtype=float).copy()
        self.other = np.asarray(other, dtype=float).copy()
        self.support_side = support_side

    def sides(self, n_links: int) -> tuple[str, ...]:
        """Side of every footstep row for ``n_links`` links."""
        swing = other_side(self.support_side)
        planned = (swing if j % 2 else self.support_side for j in range(1, n_links + 1))
        return (swing, self.support_side, *planned)

    def footsteps(self, chain: np.ndarray) -> np.ndarray:
        """(k+2, 3) poses of every footstep row for the links ``chain`` (3k,)."""
        links = np.ascontiguousarray(chain, dtype=float).reshape(-1, 3)
        return _poses(self.support, self.other, links)

    @staticmethod
    def jacobians(footsteps: np.ndarray) -> np.ndarray:
        """(k+2, 3, 3k) derivative of every footstep pose w.r.t. the links, from the poses
        (compiled: k is small).

        Link i moves footprints j >= i: ``d p_j / d(dx_i, dy_i) = R(yaw_{i-1})``,
        ``d p_j / d dyaw_i = S2 (p_j - p_i)`` and ``d yaw_j / d dyaw_i = 1``.
        """
        return _jacobians(np.ascontiguousarray(footsteps, dtype=float))

    def step_in_place(self, chain: np.ndarray) -> np.ndarray:
        """``chain`` with one more link that puts the new footprint where the same foot was
        before (footstep row k), so that no footprint moves."""
        poses = self.footsteps(chain)
        return np.concatenate([chain, relative(poses[-1], poses[-2])])

    def links_from_footsteps(self, poses: np.ndarray) -> np.ndarray:
        """(3k,) links that place footprints 1..k at ``poses`` (k, 3), in order (compiled: k
        is small)."""
        rows = np.ascontiguousarray(poses, dtype=float).reshape(-1, 3)
        return _links(self.support, rows)

    @staticmethod
    def end_jacobian(footsteps: np.ndarray) -> np.ndarray:
        """(3, 3k) derivative of the last footprint's pose w.r.t. the links: the last row of
        `jacobians`, alone (compiled: k is small)."""
        return _end_jacobian(np.ascontiguousarray(footsteps, dtype=float))

    def __repr__(self) -> str:
        return (
            f"FootstepChain(support={self.support_side} at {np.round(self.support, 3).tolist()}, "
            f"other at {np.round(self.other, 3).tolist()})"
        )
