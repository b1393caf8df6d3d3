"""Moving a free scene object (a ball) during a run, in either simulator.

`set_object_state` places the object's main body at a position with a linear velocity; a ball
on the ground also gets the spin of rolling without slipping. `KinematicSim` does it itself
(`KinematicSim.set_object_state`); for `MujocoSim` the free joint of the body is written here
through its public ``model`` and ``data`` (MuJoCo's free joint: x y z qw qx qy qz, then the
linear velocity in the world frame and the angular velocity in the body frame).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from locoman.errors import InvalidInput, UnknownChoice
from locoman.sim.protocol import Simulator


def set_object_state(
    sim: Simulator,
    name: str,
    position: Sequence[float] | np.ndarray,
    velocity: Sequence[float] | np.ndarray = (0.0, 0.0, 0.0),
) -> None:
    """Put object ``name`` at ``position`` (3,) [m] moving at ``velocity`` (3,) [m/s], upright.

    Raises:
        UnknownChoice: no such object. InvalidInput: bad vectors, or an object without a free
            joint (a table, a door), or a simulator that cannot move objects.
    """
    p = _vector(position, "object position")
    v = _vector(velocity, "object velocity")
    direct = getattr(sim, "set_object_state", None)
    if direct is not None:
        direct(name, p, v)
        return
    model, data = getattr(sim, "model", None), getattr(sim, "data", None)
    objects = getattr(sim, "objects", {})
    if model is None or data is None:
        raise InvalidInput(f"{type(sim).__name__} cannot move objects")
    if name not in objects:
        raise UnknownChoice("object", name, list(objects))
    _set_mujoco_free_body(model, data, objects[name], p, v)


def _set_mujoco_free_body(model: Any, data: Any, obj: Any, p: np.ndarray, v: np.ndarray) -> None:
    import mujoco

    body = model.body(obj.body)
    if body.jntnum[0] != 1 or model.jnt_type[body.jntadr[0]] != mujoco.mjtJoint.mjJNT_FREE:
        raise InvalidInput(f"object {obj.name!r} has no free joint: it cannot be moved")
    joint = int(body.jntadr[0])
    qadr, vadr = int(model.jnt_qposadr[joint]), int(model.jnt_dofadr[joint])
    data.qpos[qadr : qadr + 7] = [*p, 1.0, 0.0, 0.0, 0.0]
    radius = getattr(obj, "radius", None)
    spin = np.zeros(3) if radius is None else np.cross([0.0, 0.0, 1.0], v) / radius
    data.qvel[vadr : vadr + 6] = [*v, *spin]
    mujoco.mj_forward(model, data)


def _vector(value: Sequence[float] | np.ndarray, what: str) -> np.ndarray:
    a = np.asarray(value, dtype=float)
    if a.shape != (3,) or not np.all(np.isfinite(a)):
        raise InvalidInput(f"{what} must be 3 finite numbers, got {value!r}")
    return a
