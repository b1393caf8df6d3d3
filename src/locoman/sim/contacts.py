"""Contact measurement: forces on each foot, the ZMP from them, the support polygon, and the
robot's non-foot contacts with the ground.

The foot forces and the ZMP are means over the physics steps of a control period (the
force-sensor reading of that period): the servo targets change once per period, so the contact
forces ripple at the control rate (+-50 N horizontally while walking), and the last physics
step alone puts the ZMP up to 3 cm off the one that the robot's momentum obeys."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import mujoco
import numpy as np

from locoman.geometry import convex_hull
from locoman.robots import SIDES

MIN_NORMAL_FORCE = 1.0  # [N] below this total, the feet carry nothing and there is no ZMP


@dataclass(frozen=True)
class ContactSnapshot:
    """The robot's contacts at one instant.

    Attributes:
        foot_forces: total force that the world applies to each foot, world frame [N], mean
            over the physics steps since the period began (`ContactReader.begin_period`).
        foot_moments: moment of these forces about each sole's centre, world axes [N m],
            same mean.
        points: (n, 3) sole contact points of the last physics step, world frame [m].
        forces: (n, 3) force on the foot at each of these points, world frame [N].
        zmp: zero-moment point of the mean sole contact forces on the plane z =
            ``ground_height`` [m], or None when the feet carry less than `MIN_NORMAL_FORCE`.
        ground_touches: robot geoms other than the soles touching the ground.
    """

    foot_forces: dict[str, np.ndarray]
    foot_moments: dict[str, np.ndarray]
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


class ContactReader:
    """Reads the robot's contacts from MuJoCo data, averaging the foot wrenches over a period.

    Call `begin_period` before the physics steps of a control period and `accumulate` after
    each of them; `read` then gives the period's mean foot forces and ZMP (those of the last
    step alone when nothing was accumulated). A foot's wrench is every external force on its
    body (MuJoCo's ``cfrc_ext``): its sole's contacts, and forces applied to it.

    Args:
        model: the compiled model.
        sole_geoms: the sole box of each side, by name (the only collision geom of its body).
        sole_sites: the site at the centre of each sole, by side (foot moments are about it).
        robot_root: the robot's root body; every geom of its subtree belongs to the robot.
        ground_geoms: geoms that make up the ground.
        ground_height: height of the ground plane [m].
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        *,
        sole_geoms: dict[str, str],
        sole_sites: dict[str, str],
        robot_root: str,
        ground_geoms: tuple[str, ...],
        ground_height: float = 0.0,
    ):
        self.model = model
        self.ground_height = ground_height
        self._side = np.full(model.ngeom, -1)  # index in SIDES of a sole geom, else -1
        for side, name in sole_geoms.items():
            self._side[model.geom(name).id] = SIDES.index(side)
        self._feet = [int(model.geom_bodyid[model.geom(sole_geoms[s]).id]) for s in SIDES]
        self._tree = int(model.body_rootid[self._feet[0]])  # cfrc_ext is about its subtree CoM
        self._sites = [model.site(sole_sites[side]).id for side in SIDES]
        root = model.body(robot_root).id
        in_robot = [_is_in_subtree(model, int(b), root) for b in model.geom_bodyid]
        self._other_robot = np.array(in_robot) & (self._side < 0)
        self._ground = np.zeros(model.ngeom, dtype=bool)
        for name in ground_geoms:
            self._ground[model.geom(name).id] = True
        self._wrench = np.zeros(6)
        # every physics step's cfrc_ext and root CoM since the period began
        self._ext = np.zeros((8, model.nbody, 6))
        self._com = np.zeros((8, 3))
        self._count = 0

    def begin_period(self) -> None:
        """Forget the accumulated wrenches: a new control period starts."""
        self._count = 0

    def accumulate(self, data: mujoco.MjData) -> None:
        """Keep the external forces of the physics step just done for the period's mean."""
        mujoco.mj_rnePostConstraint(self.model, data)
        k = self._count
        if k == len(self._com):
            self._ext = np.concatenate([self._ext, np.zeros_like(self._ext)])
            self._com = np.concatenate([self._com, np.zeros_like(self._com)])
        self._ext[k] = data.cfrc_ext
        self._com[k] = data.subtree_com[self._tree]
        self._count = k + 1

    def read(self, data: mujoco.MjData) -> ContactSnapshot:
        """The contacts in ``data`` (after a step or `mujoco.mj_forward`), with the period's
        mean foot wrenches."""
        if self._count:
            wrench = _foot_wrenches(self._ext[: self._count, self._feet], self._com[: self._count])
        else:
            mujoco.mj_rnePostConstraint(self.model, data)
            ext = np.asarray(data.cfrc_ext)[self._feet][None]
            wrench = _foot_wrenches(ext, np.asarray(data.subtree_com[self._tree])[None])
        centres = np.array(data.site_xpos[self._sites])
        # moment about the sole centre c from the one about the origin: n_c = n_0 - c x f
        moments = wrench[:, 1] - np.cross(centres, wrench[:, 0])
        n = data.ncon
        g1 = np.asarray(data.contact.geom1[:n], dtype=int)
        g2 = np.asarray(data.contact.geom2[:n], dtype=int)
        side1, side2 = self._side[g1], self._side[g2]
        # each sole contact, once per sole geom in it (two when both geoms are soles)
        idx = np.concatenate([np.flatnonzero(side1 >= 0), np.flatnonzero(side2 >= 0)])
        # the contact-frame force acts on geom2; the frame's first row (normal) points 1 -> 2
        signs = np.where(np.arange(len(idx)) < np.count_nonzero(side1 >= 0), -1.0, 1.0)
        local = np.zeros((len(idx), 3))
        for k, i in enumerate(idx.tolist()):
            mujoco.mj_contactForce(self.model, data, i, self._wrench)
            local[k] = self._wrench[:3]
        frames = np.asarray(data.contact.frame[:n]).reshape(n, 3, 3)[idx]
        return ContactSnapshot(
            foot_forces={side: wrench[k, 0].copy() for k, side in enumerate(SIDES)},
            foot_moments={side: moments[k] for k, side in enumerate(SIDES)},
            points=np.asarray(data.contact.pos[:n])[idx].reshape(-1, 3),
            forces=signs[:, None] * np.einsum("ki,kij->kj", local, frames),
            zmp=self._zmp(wrench.sum(axis=0)),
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

    def _zmp(self, wrench: np.ndarray) -> np.ndarray | None:
        """ZMP on the ground plane of a (force, moment about the origin) pair: the point p of
        that plane about which the moment has no horizontal part."""
        (fx, fy, fz), (nx, ny, _) = wrench
        if fz < MIN_NORMAL_FORCE:
            return None
        h = self.ground_height
        return np.array([(h * fx - ny) / fz, (nx + h * fy) / fz, h])


def _foot_wrenches(ext: np.ndarray, com: np.ndarray) -> np.ndarray:
    """(sides, 2, 3): per foot, the mean force on it and the mean of its moment about the world
    origin, from steps of ``cfrc_ext`` rows ``ext`` (steps, sides, 6: torque about the CoM,
    force) and of the CoM ``com`` (steps, 3) they are about."""
    force = ext[..., 3:]
    moment = ext[..., :3] + np.cross(com[:, None, :], force)  # about the origin: n_c + c x f
    return np.stack([force.mean(axis=0), moment.mean(axis=0)], axis=1)


def _is_in_subtree(model: mujoco.MjModel, body: int, root: int) -> bool:
    while body > 0:
        if body == root:
            return True
        body = int(model.body_parentid[body])
    return False
