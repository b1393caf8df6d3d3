"""Grasping as a weld: an object is held by a hand when the controller asks for it and the palm
is within tolerance of the object's surface; the weld then keeps their relative pose as it was
at that instant (no snapping). Which hand holds what is read from ``data.eq_active``."""

from __future__ import annotations

from collections.abc import Sequence

import mujoco
import numpy as np

from locoman.errors import UnknownChoice
from locoman.robots import SIDES
from locoman.sim.build import grasp_weld_name
from locoman.sim.objects import SceneObject
from locoman.sim.robot_model import PALM_POINT_RADIUS

_DISTMAX = 10.0  # [m] distances beyond this are reported as this


class Grasps:
    """The grasp welds of a model.

    Args:
        model: the compiled model (with the welds of `build_spec`).
        palm_geoms: the palm-point geom of each side.
        objects: the scene's objects; those with grasp geoms can be grasped.
        tolerance: largest palm-to-surface distance at which a grasp engages [m].
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        *,
        palm_geoms: dict[str, str],
        objects: Sequence[SceneObject],
        tolerance: float,
    ):
        self.model = model
        self.tolerance = tolerance
        self._palm = {side: model.geom(name).id for side, name in palm_geoms.items()}
        self._targets = {o.name: [model.geom(g).id for g in o.grasp_geoms] for o in objects}
        self._targets = {name: ids for name, ids in self._targets.items() if ids}
        self._weld = {
            (side, name): model.equality(grasp_weld_name(side, name)).id
            for side in SIDES
            for name in self._targets
        }
        self._fromto = np.zeros(6)

    @property
    def graspable(self) -> list[str]:
        """Names of the objects that can be grasped."""
        return list(self._targets)

    def _check(self, side: str, obj: str | None = None) -> None:
        if side not in SIDES:
            raise UnknownChoice("side", side, SIDES)
        if obj is not None and obj not in self._targets:
            raise UnknownChoice("graspable object", obj, self.graspable)

    def distance(self, data: mujoco.MjData, side: str, obj: str) -> float:
        """Distance from the ``side`` palm point to the surface of ``obj`` [m] (negative inside)."""
        self._check(side, obj)
        return PALM_POINT_RADIUS + min(
            mujoco.mj_geomDistance(self.model, data, self._palm[side], g, _DISTMAX, self._fromto)
            for g in self._targets[obj]
        )

    def held(self, data: mujoco.MjData, side: str) -> str | None:
        """The object held in the ``side`` hand, or None."""
        self._check(side)
        for (s, name), eq in self._weld.items():
            if s == side and data.eq_active[eq]:
                return name
        return None

    def grasp(self, data: mujoco.MjData, side: str, obj: str) -> bool:
        """Weld ``obj`` to the ``side`` hand if the palm is within tolerance of it and that hand
        is empty; returns whether ``obj`` is now held by it."""
        self._check(side, obj)
        current = self.held(data, side)
        if current is not None:
            return current == obj
        if self.distance(data, side, obj) > self.tolerance:
            return False
        eq = self._weld[(side, obj)]
        b1, b2 = self.model.eq_obj1id[eq], self.model.eq_obj2id[eq]
        R1 = data.xmat[b1].reshape(3, 3)
        inv = np.zeros(4)
        mujoco.mju_negQuat(inv, data.xquat[b1])
        relquat = np.zeros(4)
        mujoco.mju_mulQuat(relquat, inv, data.xquat[b2])
        # relpose: pose of body2 in the frame of body1, anchored at body2's origin
        self.model.eq_data[eq, 0:3] = 0.0
        self.model.eq_data[eq, 3:6] = R1.T @ (data.xpos[b2] - data.xpos[b1])
        self.model.eq_data[eq, 6:10] = relquat
        data.eq_active[eq] = 1
        return True

    def release(self, data: mujoco.MjData, side: str) -> str | None:
        """Open the ``side`` hand; returns what it held."""
        self._check(side)
        held = self.held(data, side)
        if held is not None:
            data.eq_active[self._weld[(side, held)]] = 0
        return held
