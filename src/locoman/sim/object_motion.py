"""Moving a free scene object (a ball) during a run, in either simulator.

`set_object_state` places the object's main body at a position with a linear velocity, through
the simulator's own ``set_object_state`` (`KinematicSim.set_object_state`,
`MujocoSim.set_object_state`: a ball on the ground also gets the spin of rolling without
slipping).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from locoman.errors import InvalidInput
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
    move = getattr(sim, "set_object_state", None)
    if move is None:
        raise InvalidInput(f"{type(sim).__name__} cannot move objects")
    move(name, p, v)


def _vector(value: Sequence[float] | np.ndarray, what: str) -> np.ndarray:
    a = np.asarray(value, dtype=float)
    if a.shape != (3,) or not np.all(np.isfinite(a)):
        raise InvalidInput(f"{what} must be 3 finite numbers, got {value!r}")
    return a
