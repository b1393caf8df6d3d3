"""The paper's resolution law: projected, damped pseudo-inverses (eq. 11-13).

With ``J_i v = r_i`` the rows of level i (highest first) and ``P_{i-1}`` the projector onto the
null space of the levels above,

    v_i = v_{i-1} + (J_i P_{i-1})^# (r_i - J_i v_{i-1}),   v_0 = 0,   P_0 = I,
    P_i = I - (J_i^A)^+ J_i^A,   J_i^A = [J_1; ...; J_i],

``#`` the damped pseudo-inverse ``A^T (A A^T + mu^2 I)^-1``. The projector is updated level by
level, ``P_i = P_{i-1} - A^T (A A^T + eps^2 I)^-1 A`` with ``A = J_i P_{i-1}`` (``P`` symmetric
and idempotent makes this the projector of eq. 13; the tiny ``eps`` keeps directions with
singular values far below it free instead of dividing by zero). Per level, then: one small
Cholesky factorization of ``A A^T`` (m x m) solved for the task's right-hand side with damping
``mu``, and for ``A`` with ``eps``. A level with more rows than the freedom left is solved
in the column space instead, ``(A^T A + mu^2 I)^-1 A^T r``, and ends the stack. LAPACK is
called directly: numpy's wrappers cost more than the factorizations at these sizes. Joint limits
are not enforced.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from scipy.linalg import lapack

from locoman.control.stack import LevelRows
from locoman.errors import InvalidInput


class ProjectedLaw:
    """Eq. (11)-(13) with damped least squares.

    Args:
        damping: ``mu`` of the damped pseudo-inverse, in the unit of the rows' singular values
            (rows in m and rad per unit of v); small: it only tames singularities.
        rank_tolerance: ``eps`` of the projectors: directions whose singular values are well
            above it are removed from the null space, those well below it stay free.
    """

    name = "projected"

    def __init__(self, *, damping: float = 1e-3, rank_tolerance: float = 1e-6):
        for what, value in (("damping", damping), ("rank_tolerance", rank_tolerance)):
            if not (np.isfinite(value) and value > 0):
                raise InvalidInput(f"{what} must be a positive number, got {value}")
        self.damping = float(damping)
        self.rank_tolerance = float(rank_tolerance)

    def solve(self, levels: Sequence[LevelRows], q: np.ndarray) -> np.ndarray:
        """``v`` (nv,) of the levels in priority order; ``q`` is not used (no limits)."""
        del q
        active = [level for level in levels if level.size]
        if not active:
            raise InvalidInput("the stack has no row")
        n = active[0].J.shape[1]
        v = np.zeros(n)
        P: np.ndarray | None = None  # None: the identity
        free = n  # directions left, counting every level as full rank
        mu2, eps2 = self.damping**2, self.rank_tolerance**2
        for i, level in enumerate(active):
            J, m = level.J, level.size
            A = J if P is None else J @ P
            b = level.rate if i == 0 else level.rate - J @ v
            if m > free:  # more rows than freedom: least squares in the column space
                H = A.T @ A
                H.flat[:: n + 1] += mu2
                v += _solve_spd(H, A.T @ b)
                break
            G = A @ A.T
            diagonal = G.flat[:: m + 1].copy()
            G.flat[:: m + 1] = diagonal + mu2
            v += A.T @ _solve_spd(G, b)
            if i == len(active) - 1:
                break
            G.flat[:: m + 1] = diagonal + eps2
            AX = A.T @ _solve_spd(G, A)
            P = np.eye(n) - AX if P is None else P - AX
            free -= m
        return v

    def __repr__(self) -> str:
        return f"ProjectedLaw(damping={self.damping:g}, rank_tolerance={self.rank_tolerance:g})"


def _solve_spd(G: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``G^-1 b`` for a symmetric positive definite ``G`` (Cholesky); least squares if LAPACK
    finds it singular."""
    _, x, info = lapack.dposv(G, b)
    if info != 0:
        return np.linalg.lstsq(G, b, rcond=None)[0]
    return np.asarray(x)
