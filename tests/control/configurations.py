"""Random configurations of the controller tests."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from locoman.robots import Robot


def random_q(robot: Robot, seed: int) -> NDArray[np.float64]:
    """Half-sitting, joints perturbed inside the limits, the base moved."""
    rng = np.random.default_rng(seed)
    q = robot.half_sitting()
    q[7:] = np.clip(
        q[7:] + rng.uniform(-0.2, 0.2, q[7:].size), robot.lower_limits, robot.upper_limits
    )
    v = np.zeros(robot.nv)
    v[:6] = rng.normal(0.0, 0.2, 6)
    return robot.integrate(q, v)
