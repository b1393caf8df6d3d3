"""Gains of Kajita's ZMP preview control with integral action (Katayama's augmented system).

With ``e(i) = p(i) - p_ref(i)`` the ZMP tracking error of the cart-table model, the jerk is

    u(k) = -ks * sum_{i=0..k} e(i) - kx @ x(k) + sum_{j=1..N} f[j-1] * p_ref(k+j)

so ``f[0] == ks``; ``f`` peaks a few samples later and decays toward 0. The gains come from the
discrete algebraic Riccati equation of the augmented system ``(e, Δx)`` driven by ``Δu``
(docs/walking.md derives it).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import scipy.linalg
from numpy.typing import NDArray

from locoman.checks import positive
from locoman.errors import InvalidInput
from locoman.walking.cart_table import cart_table


@dataclass(frozen=True, repr=False)
class PreviewGains:
    """Preview-control gains for one set of parameters; arrays are read-only (cached, shared).

    Attributes:
        ks: gain on the running sum of ZMP errors [1/s³].
        kx: (3,) state feedback on (c [m], c' [m/s], c'' [m/s²]) [1/s³, 1/s², 1/s].
        f: (N,) preview gains on p_ref(k+1) ... p_ref(k+N) [1/s³]; ``f[0] == ks``.
        zc, dt, q, r, g: the parameters they were computed for [m], [s], -, -, [m/s²].
    """

    ks: float
    kx: NDArray[np.float64]
    f: NDArray[np.float64]
    zc: float
    dt: float
    q: float
    r: float
    g: float

    @property
    def horizon(self) -> float:
        """Preview horizon N * dt [s]."""
        return len(self.f) * self.dt

    @property
    def terminal(self) -> float:
        """``kx[0] - sum(f)``: the weight of the preview gains beyond the window.

        The infinite-horizon gains sum to ``kx[0]``; weighting ``p_ref(k+N)`` by this remainder
        is the exact infinite-horizon law for a reference held constant after the window.
        """
        return float(self.kx[0] - self.f.sum())

    def __repr__(self) -> str:
        kx = ", ".join(f"{v:.6g}" for v in self.kx)
        return (
            f"PreviewGains(zc={self.zc} m, dt={self.dt} s, N={len(self.f)}, q={self.q}, "
            f"r={self.r}: ks={self.ks:.6g}, kx=({kx}), f[0]={self.f[0]:.6g}, "
            f"f[-1]={self.f[-1]:.6g})"
        )


def preview_gains(
    zc: float, dt: float, horizon: float, *, q: float = 1.0, r: float = 1e-6, g: float = 9.81
) -> PreviewGains:
    """Preview gains for CoM height zc [m], period dt [s] and preview horizon [s].

    ``q`` weighs the squared ZMP error, ``r`` the squared jerk increment; ``N = round(horizon /
    dt)`` preview gains. Results are cached by parameters.
    """
    zc = positive("zc", zc, "[m]")
    dt = positive("dt", dt, "[s]")
    horizon = positive("horizon", horizon, "[s]")
    if horizon < dt:
        raise InvalidInput(f"horizon ({horizon!r} s) must be at least dt ({dt!r} s)")
    return _gains(
        zc,
        dt,
        round(horizon / dt),
        positive("q", q, "(weight)"),
        positive("r", r, "(weight)"),
        positive("g", g, "[m/s²]"),
    )


@lru_cache(maxsize=32)
def _gains(zc: float, dt: float, n: int, q: float, r: float, g: float) -> PreviewGains:
    model = cart_table(zc=zc, dt=dt, g=g)
    a, b, c = model.a, model.b[:, None], model.c[None, :]
    # augmented state (e(k), Δx(k)), input Δu(k)
    a_aug = np.block([[np.eye(1), c @ a], [np.zeros((3, 1)), a]])
    b_aug = np.vstack([c @ b, b])
    i_aug = np.array([[1.0], [0.0], [0.0], [0.0]])
    f_aug = np.vstack([c @ a, a])
    q_aug = np.zeros((4, 4))
    q_aug[0, 0] = q
    p = scipy.linalg.solve_discrete_are(a_aug, b_aug, q_aug, np.array([[r]]))
    gain_row = np.linalg.solve(r + b_aug.T @ p @ b_aug, b_aug.T)  # (1, 4)
    kx = (gain_row @ p @ f_aug).ravel()
    a_closed = a_aug - b_aug @ (gain_row @ p @ a_aug)
    f = np.empty(n)
    x = p @ i_aug
    for j in range(n):  # f[j] = (r + B'PB)^-1 B' (Ac')^j P I
        f[j] = (gain_row @ x).item()
        x = a_closed.T @ x
    ks = float(f[0])  # (r + B'PB)^-1 B'P I: the integral gain is the first preview gain
    for array in (kx, f):
        array.flags.writeable = False
    return PreviewGains(ks=ks, kx=kx, f=f, zc=zc, dt=dt, q=q, r=r, g=g)
