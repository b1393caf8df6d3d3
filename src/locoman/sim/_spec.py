"""Small `mujoco.MjSpec` helpers that work the same on MuJoCo 3.2 and 4.x.

MuJoCo 3.2's element constructors take no keyword arguments, its spec has no ``compiler`` or
``option`` accessor, a material names one texture, an equality constraint has no ``objtype`` and
a joint's damping is one number; 4.x changed all five. locoman makes every spec element
through these.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, TypeVar

import mujoco
import numpy as np

T = TypeVar("T")


def quat_wxyz(R: np.ndarray) -> tuple[float, float, float, float]:
    """MuJoCo quaternion (w x y z) of a rotation matrix."""
    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, np.ascontiguousarray(R, dtype=float).ravel())
    return (float(q[0]), float(q[1]), float(q[2]), float(q[3]))


def new_spec(name: str) -> mujoco.MjSpec:
    """An empty spec whose angles are in radians (MJCF's default is degrees)."""
    spec = mujoco.MjSpec()
    spec.modelname = name
    compiler = getattr(spec, "compiler", spec)  # 3.2 keeps compiler flags on the spec
    compiler.degree = False
    return spec


def add(adder: Callable[[], T], **attrs: Any) -> T:
    """Create a spec element with ``adder`` (e.g. ``body.add_geom``) and set its attributes."""
    element = adder()
    for key, value in attrs.items():
        setattr(element, key, value)
    return element


def set_texture(material: Any, texture: str) -> None:
    """Give ``material`` its colour texture."""
    if hasattr(material, "textures"):
        material.textures[int(mujoco.mjtTextureRole.mjTEXROLE_RGB)] = texture
    else:
        material.texture = texture


def set_damping(joint: Any, damping: float) -> None:
    """Linear viscous damping of a joint [N m s/rad or N s/m]."""
    if isinstance(joint.damping, float):
        joint.damping = damping
    else:
        joint.damping = [damping] + [0.0] * (len(joint.damping) - 1)


def add_body_weld(spec: mujoco.MjSpec, *, name: str, body1: str, body2: str) -> Any:
    """An inactive weld of ``body2`` to ``body1``, engaged later through ``data.eq_active``."""
    eq = add(
        spec.add_equality,
        name=name,
        type=mujoco.mjtEq.mjEQ_WELD,
        name1=body1,
        name2=body2,
        active=False,
    )
    if hasattr(eq, "objtype"):
        eq.objtype = mujoco.mjtObj.mjOBJ_BODY
    return eq
