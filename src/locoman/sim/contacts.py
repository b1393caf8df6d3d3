"""Contact measurement: forces on each foot, the ZMP from them, the support polygon, and the
robot's non-foot contacts with the ground."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import mujoco
import numpy as np

from locoman.robots import SIDES

MIN_NORMAL_FORCE = 1.0  # [N] below this total, the feet carry nothing and there is no ZMP


@dataclass(frozen=True)
class ContactSnapshot:
    """The robot's contacts at one instant.

    Attributes:
        foot_forces: total force that the world applies to each foot, world frame [N].
        points: (n, 3) sole contact points, world frame [m].
        forces: (n, 3) force on the foot at each of these points, world frame [N].
        zmp: zero-moment point of the sole contact forces on the plane z = ``ground_height``
            [m], or None when the feet carry less than `MIN_NORMAL_FORCE`.
        ground_touches: robot geoms other than the soles touching the ground.
    """

    foot_forces: dict[str, np.ndarray]
    points: np.ndarray
    forces: np.ndarray
    zmp: np.ndarray | None
    ground_touches: tuple[str, ...]

    @cached_property
    def support_polygon(self) -> np.ndarray:
        """(k, 2) convex hull of the sole contact points, counter-clockwise [m]."""
        return convex_hull(self.points[:, :2])

    def in_contact(self, side: str, *, threshold: float = MIN_NORMAL_FORCE) -> bool:
        """Whether the ``side`` foot carries more than ``threshold`` newtons."""
        return bool(self.foot_forces[side][2] > threshold)


def convex_hull(points: np.ndarray) -> np.ndarray:
    """(k, 2) convex hull of 2D ``points`` (n, 2), counter-clockwise (Andrew's monotone chain);
    collinear points are dropped."""
    pts = sorted({(float(x), float(y)) for x, y in np.asarray(points, dtype=float).reshape(-1, 2)})
    if len(pts) < 3:
        return np.array(pts, dtype=float).reshape(-1, 2)

    def half(seq: list[tuple[float, float]]) -> list[tuple[float, float]]:
        out: list[tuple[float, float]] = []
        for p in seq:
            while len(out) >= 2:
                (ax, ay), (bx, by) = out[-2], out[-1]
                if (bx - ax) * (p[1] - ay) - (by - ay) * (p[0] - ax) > 1e-12:
                    break
                out.pop()
            out.append(p)
        return out

    lower, upper = half(pts), half(pts[::-1])
    return np.array(lower[:-1] + upper[:-1], dtype=float)


class ContactReader:
    """Reads the robot's contacts from MuJoCo data.

    Args:
        model: the compiled model.
        sole_geoms: the sole box of each side, by name.
        robot_root: the robot's root body; every geom of its subtree belongs to the robot.
        ground_geoms: geoms that make up the ground.
        ground_height: height of the ground plane [m].
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        *,
        sole_geoms: dict[str, str],
        robot_root: str,
        ground_geoms: tuple[str, ...],
        ground_height: float = 0.0,
    ):
        self.model = model
        self.ground_height = ground_height
        self._side = np.full(model.ngeom, -1)  # index in SIDES of a sole geom, else -1
        for side, name in sole_geoms.items():
            self._side[model.geom(name).id] = SIDES.index(side)
        root = model.body(robot_root).id
        in_robot = [_is_in_subtree(model, int(b), root) for b in model.geom_bodyid]
        self._other_robot = np.array(in_robot) & (self._side < 0)
        self._ground = np.zeros(model.ngeom, dtype=bool)
        for name in ground_geoms:
            self._ground[model.geom(name).id] = True
        self._wrench = np.zeros(6)

    def read(self, data: mujoco.MjData) -> ContactSnapshot:
        """The contacts in ``data`` (after a step or `mujoco.mj_forward`)."""
        n = data.ncon
        g1 = np.asarray(data.contact.geom1[:n], dtype=int)
        g2 = np.asarray(data.contact.geom2[:n], dtype=int)
        side1, side2 = self._side[g1], self._side[g2]
        # each sole contact, once per sole geom in it (two when both geoms are soles)
        idx = np.concatenate([np.flatnonzero(side1 >= 0), np.flatnonzero(side2 >= 0)])
        sides = np.concatenate([side1[side1 >= 0], side2[side2 >= 0]])
        # the contact-frame force acts on geom2; the frame's first row (normal) points 1 -> 2
        signs = np.where(np.arange(len(idx)) < np.count_nonzero(side1 >= 0), -1.0, 1.0)
        local = np.zeros((len(idx), 3))
        for k, i in enumerate(idx.tolist()):
            mujoco.mj_contactForce(self.model, data, i, self._wrench)
            local[k] = self._wrench[:3]
        frames = np.asarray(data.contact.frame[:n]).reshape(n, 3, 3)[idx]
        F = signs[:, None] * np.einsum("ki,kij->kj", local, frames)
        P = np.asarray(data.contact.pos[:n])[idx].reshape(-1, 3)
        foot = {side: F[sides == k].sum(axis=0) for k, side in enumerate(SIDES)}
        return ContactSnapshot(
            foot_forces=foot,
            points=P,
            forces=F,
            zmp=self._zmp(P, F),
            ground_touches=self._touches(g1, g2),
        )

    def ground_touches(self, data: mujoco.MjData) -> tuple[str, ...]:
        """Robot geoms other than the soles touching the ground (cheaper than `read`)."""
        n = data.ncon
        return self._touches(
            np.asarray(data.contact.geom1[:n], dtype=int),
            np.asarray(data.contact.geom2[:n], dtype=int),
        )

    def _touches(self, g1: np.ndarray, g2: np.ndarray) -> tuple[str, ...]:
        robot1, robot2 = self._other_robot[g1], self._other_robot[g2]
        hits = np.concatenate([g1[robot1 & self._ground[g2]], g2[robot2 & self._ground[g1]]])
        return tuple(sorted({self.model.geom(int(g)).name for g in hits}))

    def _zmp(self, P: np.ndarray, F: np.ndarray) -> np.ndarray | None:
        fz = F[:, 2].sum() if len(F) else 0.0
        if fz < MIN_NORMAL_FORCE:
            return None
        dz = P[:, 2] - self.ground_height
        x = (P[:, 0] * F[:, 2] - dz * F[:, 0]).sum() / fz
        y = (P[:, 1] * F[:, 2] - dz * F[:, 1]).sum() / fz
        return np.array([x, y, self.ground_height])


def _is_in_subtree(model: mujoco.MjModel, body: int, root: int) -> bool:
    while body > 0:
        if body == root:
            return True
        body = int(model.body_parentid[body])
    return False
