"""The preview-controlled cart table on one ZMP reference, computed many ticks at a time.

Per axis the closed loop of one tick is linear in ``s = (c, c', c'', e)`` (cart-table state
[m, m/s, m/s²] and ``e`` the sum of ZMP errors before the tick [m]): with the jerk
``u = preview - kx x - ks e(k+1)`` and ``e(k+1) = e + c x - p_ref(k)``,

    s(k+1) = F s(k) + w(k),   F = [[a - b (kx + ks c), -ks b], [c, 1]],
    w(k) = (b (preview(k) + ks p_ref(k)), -p_ref(k)),

``preview(k) = sum_j f_j p_ref(k + j)``, j = 1..N. The reference is known ahead, so ``w`` is;
the states of n ticks are summed by doubling, ``s(k) += F^d s(k - d)`` for d = 1, 2, 4, ...
(log2 n vectorized steps instead of n small ones).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from scipy.signal import fftconvolve

from locoman.walking.cart_table import CartTable
from locoman.walking.gains import PreviewGains

FloatArray = NDArray[np.float64]


def step_matrix(model: CartTable, gains: PreviewGains) -> FloatArray:
    """F (4, 4) of one tick (see the module docstring)."""
    F = np.zeros((4, 4))
    F[:3, :3] = model.a - np.outer(model.b, gains.kx + gains.ks * model.c)
    F[:3, 3] = -gains.ks * model.b
    F[3, :3] = model.c
    F[3, 3] = 1.0
    return F


class PreviewRun:
    """One ZMP reference ``zref`` (L, 2) [m] from sample ``zbase`` on (held after its end).

    Args:
        model, gains: the cart table and its preview gains.
        weights: (N,) preview weights (the gains, the last one carrying the infinite-horizon
            remainder) [1/s³].
        zbase: sample of ``zref[0]``.
        zref: (L, 2) the reference [m].
        step: F (4, 4), `step_matrix`.
    """

    def __init__(
        self,
        model: CartTable,
        gains: PreviewGains,
        weights: FloatArray,
        zbase: int,
        zref: FloatArray,
        step: FloatArray,
    ):
        self.zbase, self.zref, self.last = zbase, zref, len(zref) - 1
        self.step, self.zmp_row = step, model.c
        # preview terms at samples zbase - 1 ... zbase + L - 2, then constant
        if len(zref) == 1:  # held from the start
            self.previews = weights.sum() * zref
        else:
            held = np.vstack([zref, np.repeat(zref[-1:], len(weights) - 1, axis=0)])
            self.previews = fftconvolve(held, weights[::-1, None], mode="valid", axes=0)
        ahead = np.vstack([self.previews[1:], self.previews[-1:]])
        self.inputs = np.empty((len(zref), 4, 2))  # w at samples zbase ... zbase + L - 1
        self.inputs[:, :3] = model.b[:, None] * (ahead + gains.ks * zref)[:, None, :]
        self.inputs[:, 3] = -zref

    def zmp_ref(self, k: int) -> FloatArray:
        """(2,) the reference at sample k >= zbase [m]."""
        return self.zref[min(k - self.zbase, self.last)]

    def preview(self, k: int) -> FloatArray:
        """(2,) the preview term of the tick at sample k >= zbase - 1 [m/s³]."""
        return self.previews[min(k + 1 - self.zbase, self.last)]

    def states(self, k0: int, s0: FloatArray, n: int) -> FloatArray:
        """(n + 1, 4, 2) states at samples k0 ... k0 + n from ``s0`` (4, 2) at k0 >= zbase."""
        s = np.empty((4, n + 1, 2))
        s[:, 0] = s0
        index = np.minimum(np.arange(k0, k0 + n) - self.zbase, self.last)
        s[:, 1:] = self.inputs[index].transpose(1, 0, 2)
        power, d = self.step, 1
        while d <= n:
            s[:, d:] += (power @ s[:, :-d].reshape(4, -1)).reshape(4, -1, 2)
            power, d = power @ power, 2 * d
        return s.transpose(1, 0, 2)
