"""The virtual footstep chain: footprint poses as an SE(2) chain, with analytic Jacobians.

Footprint 0 is the current support foot (fixed); link j (j = 1..k) holds ``(dx_j, dy_j,
dyaw_j)``, the pose of footprint j in the frame of footprint j-1 [m, m, rad]; sides alternate.
Footsteps are numbered as in a plan: row 0 is the other current foot (fixed), row 1 footprint 0,
row 1 + j footprint j. With k links the final stance is rows k and k + 1.
"""

from __future__ import annotations

import math
from itertools import pairwise

import numpy as np

from locoman.geometry import S2, other_side, relative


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
        x, y, yaw = (float(v) for v in self.support)
        poses = [self.other.tolist(), [x, y, yaw]]
        for dx, dy, dyaw in np.asarray(chain, dtype=float).reshape(-1, 3).tolist():
            c, s = math.cos(yaw), math.sin(yaw)  # a plain loop: k is small
            x, y, yaw = x + c * dx - s * dy, y + s * dx + c * dy, yaw + dyaw
            poses.append([x, y, yaw])
        return np.array(poses)

    @staticmethod
    def jacobians(footsteps: np.ndarray) -> np.ndarray:
        """(k+2, 3, 3k) derivative of every footstep pose w.r.t. the links, from the poses.

        Link i moves footprints j >= i: ``d p_j / d(dx_i, dy_i) = R(yaw_{i-1})``,
        ``d p_j / d dyaw_i = S2 (p_j - p_i)`` and ``d yaw_j / d dyaw_i = 1``.
        """
        P = footsteps[1:, :2]  # footprints 0..k
        yaw = footsteps[1:, 2]
        k = P.shape[0] - 1
        J = np.zeros((k + 2, 3, k, 3))
        if k == 0:
            return J.reshape(2, 3, 0)
        mask = (np.arange(1, k + 1)[None, :] <= np.arange(k + 1)[:, None]).astype(float)  # (k+1, k)
        c, s = np.cos(yaw[:-1]), np.sin(yaw[:-1])
        R = np.stack([np.stack([c, -s], -1), np.stack([s, c], -1)], -2)  # (k, 2, 2), R(yaw_{i-1})
        J[1:, :2, :, :2] = mask[:, None, :, None] * R.transpose(1, 0, 2)[None]
        arm = P[:, None, :] - P[None, 1:, :]  # (k+1, k, 2): p_j - p_i
        J[1:, :2, :, 2] = mask[:, None, :] * np.einsum("ab,jib->jai", S2, arm)
        J[1:, 2, :, 2] = mask
        return J.reshape(k + 2, 3, 3 * k)

    def step_in_place(self, chain: np.ndarray) -> np.ndarray:
        """``chain`` with one more link that puts the new footprint where the same foot was
        before (footstep row k), so that no footprint moves."""
        poses = self.footsteps(chain)
        return np.concatenate([chain, relative(poses[-1], poses[-2])])

    def links_from_footsteps(self, poses: np.ndarray) -> np.ndarray:
        """(3k,) links that place footprints 1..k at ``poses`` (k, 3), in order."""
        poses = np.asarray(poses, dtype=float).reshape(-1, 3)
        if not poses.size:
            return np.zeros(0)
        previous = np.empty_like(poses)
        previous[0], previous[1:] = self.support, poses[:-1]
        c, s = np.cos(previous[:, 2]), np.sin(previous[:, 2])
        d = poses - previous
        links = np.empty_like(poses)
        links[:, 0] = c * d[:, 0] + s * d[:, 1]
        links[:, 1] = -s * d[:, 0] + c * d[:, 1]
        links[:, 2] = (d[:, 2] + np.pi) % (2 * np.pi) - np.pi
        return links.ravel()

    @staticmethod
    def end_jacobian(footsteps: np.ndarray) -> np.ndarray:
        """(3, 3k) derivative of the last footprint's pose w.r.t. the links: the last row of
        `jacobians`, alone (a loop on floats: k is small)."""
        poses = footsteps.tolist()
        x_end, y_end = poses[-1][0], poses[-1][1]
        rows: tuple[list[float], list[float], list[float]] = ([], [], [])
        for (_, _, yaw), (x, y, _) in pairwise(poses[1:]):
            c, s = math.cos(yaw), math.sin(yaw)  # R(yaw_{i-1}) for link i, arm p_k - p_i
            rows[0].extend((c, -s, -(y_end - y)))
            rows[1].extend((s, c, x_end - x))
            rows[2].extend((0.0, 0.0, 1.0))
        return np.array(rows, dtype=float).reshape(3, -1)

    def __repr__(self) -> str:
        return (
            f"FootstepChain(support={self.support_side} at {np.round(self.support, 3).tolist()}, "
            f"other at {np.round(self.other, 3).tolist()})"
        )
