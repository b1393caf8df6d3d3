"""The cart-table model of Kajita et al. (2003), discretized with a jerk input.

Per horizontal axis the state is ``x = (c, c', c'')`` (CoM position [m], velocity [m/s],
acceleration [m/s²]); the input is the CoM jerk ``u`` [m/s³] held over one period ``dt``; the
output is the ZMP of a cart of height ``zc`` on a massless table: ``p = c - zc / g * c''``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray


@dataclass(frozen=True)
class CartTable:
    """``x(k+1) = a @ x(k) + b * u(k)``, ``p(k) = c @ x(k)``: a (3, 3), b (3,), c (3,)."""

    a: NDArray[np.float64]
    b: NDArray[np.float64]
    c: NDArray[np.float64]


def cart_table(*, zc: float, dt: float, g: float) -> CartTable:
    """Exact discretization (zero-order hold on the jerk) for CoM height zc [m], period dt [s]."""
    a = np.array([[1.0, dt, dt * dt / 2.0], [0.0, 1.0, dt], [0.0, 0.0, 1.0]])
    b = np.array([dt**3 / 6.0, dt * dt / 2.0, dt])
    c = np.array([1.0, 0.0, -zc / g])
    for array in (a, b, c):
        array.flags.writeable = False
    return CartTable(a, b, c)
