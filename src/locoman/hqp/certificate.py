"""The KKT certificate of strict-priority equality levels under bounds (`locoman.hqp.bounded`).

x is the lexicographic optimum when, for every level i, it minimizes
``f_i = 1/2 ||A_i x - b_i||^2`` under the bounds and ``A_j x = A_j x`` (j < i): with N an
orthonormal basis of ``null(A_{<i})`` and ``g = A_i' (A_i x - b_i)``, ``N' g + N_W' nu = 0``
(``N_W``: the rows of N of the bounds in W) with ``nu >= 0`` at an upper side, ``<= 0`` at a
lower one (free when ``lb == ub``). A level met exactly (``|g| <= EXACT_TOL``) passes at once;
the minimum norm is checked as a last level (``g = x``, N the null space of every level). The
check is independent of how x was found: any multipliers that pass prove optimality.

The bases N depend on A only (not on x nor on the working set): `NullSpaces` computes each one
when a level first needs it, from the nearest one above (one rank-revealing QR of the rows in
between), and keeps it for every later certificate of the same solve.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import nnls

from locoman.hqp.cascade_algebra import DUAL_TOL, IntArray, _RowSpace
from locoman.hqp.level import FloatArray

STATIONARITY_TOL = 1e-9
EXACT_TOL = 1e-12


@dataclass(frozen=True)
class WorkingSet:
    """Bounds held at a side: ``index`` (w,) of the variables, ``upper`` (w,) True at the upper
    bound (the warm start of the next solve)."""

    index: IntArray
    upper: NDArray[np.bool_]

    @classmethod
    def empty(cls) -> WorkingSet:
        """No bound held."""
        return cls(np.zeros(0, dtype=np.intp), np.zeros(0, dtype=bool))


@dataclass(frozen=True)
class Verdict:
    """Result of `certify`: ``optimal``; else ``level`` (index, ``len(sizes)`` for the minimum
    norm) that fails and ``release``, the positions in the working set of the bounds that a
    direction improving that level leaves (None or empty: none found)."""

    optimal: bool
    level: int = -1
    release: IntArray | None = None


class NullSpaces:
    """Orthonormal bases (n, d) of ``null(A_{<i})`` for the levels i of A (m, n), level i the
    rows ``ends[i-1]:ends[i]`` (i = ``len(ends)``: every row), computed when first asked."""

    __slots__ = ("A", "known", "starts")

    def __init__(self, A: FloatArray, ends: list[int]):
        self.A = A
        self.starts = [0, *ends]
        self.known: dict[int, FloatArray] = {}

    def seed(self, bases: dict[int, FloatArray]) -> None:
        """Take bases already known (`target`'s with nothing held), by level."""
        self.known.update(bases)

    def at(self, i: int) -> FloatArray:
        """The basis of ``null(A_{<i})``, Fortran order."""
        N = self.known.get(i)
        if N is not None:
            return N
        above = [j for j in self.known if j < i]
        j = max(above, default=0)
        base = self.known[j] if above else np.eye(self.A.shape[1], order="F")
        rows = self.A[self.starts[j] : self.starts[i]]
        if rows.shape[0] and base.shape[1]:
            space = _RowSpace(rows @ base)
            base = space.rotate(base)[:, space.rank :]
        self.known[i] = base
        return base


def certify(
    A: FloatArray,
    b: FloatArray,
    ends: list[int],
    x: FloatArray,
    work: WorkingSet,
    pinned: NDArray[np.bool_],
    spaces: NullSpaces | None = None,
) -> Verdict:
    """Check the KKT conditions of every level at x (see the module docstring).

    Args:
        A, b: (m, n), (m,) the stacked levels; level i is rows ``ends[i-1]:ends[i]``.
        x: (n,) the point, within the bounds, with the working set's entries on their sides.
        work: the bounds active at x.
        pinned: (w,) True for a bound of W with ``lb == ub`` (its multiplier is free).
        spaces: the null spaces of A's levels, shared by the certificates of one solve.
    """
    spaces = NullSpaces(A, ends) if spaces is None else spaces
    sizes = np.diff([0, *ends])
    spread = np.zeros((len(ends), A.shape[0]))  # row i: the residuals of level i's rows
    spread[np.repeat(np.arange(len(ends)), sizes), np.arange(A.shape[0])] = A @ x - b
    gradients = spread @ A  # every level's g at once
    scales = np.abs(gradients).max(axis=1, initial=0.0).tolist()
    for i in [*(i for i, scale in enumerate(scales) if scale > EXACT_TOL), len(ends)]:
        g = x if i == len(ends) else gradients[i]  # the minimum norm, below every level
        scale = float(np.abs(g).max(initial=0.0)) if i == len(ends) else scales[i]
        if scale <= EXACT_TOL:
            continue
        N = spaces.at(i)
        if N.shape[1] == 0:
            break  # nothing moves without changing a level above: the rest is optimal
        release = _stationary(N, g, scale, work, pinned)
        if release is not None:
            return Verdict(False, i, release)
    return Verdict(True)


def _stationary(
    N: FloatArray, g: FloatArray, scale: float, work: WorkingSet, pinned: NDArray[np.bool_]
) -> IntArray | None:
    """None when ``N' g + N_W' nu = 0`` has a solution with the signs of the working set
    (nonnegative least squares); else the positions in the working set of the bounds that
    the improving direction ``-N residual`` leaves (it keeps the levels above: it is in N)."""
    ng = N.T @ g
    W = work.index
    if W.size == 0:
        return None if float(np.abs(ng).max()) <= STATIONARITY_TOL * (1.0 + scale) else W
    # nu = sign * mu, mu >= 0 (free for a pinned bound: both signs as two columns)
    C = N[W].T * np.where(work.upper, 1.0, -1.0)  # (d, w)
    C = np.hstack([C, -C[:, pinned]]) if pinned.any() else C
    mu, _ = nnls(C, -ng)
    residual = ng + C @ mu
    if float(np.abs(residual).max()) <= STATIONARITY_TOL * (1.0 + scale):
        return None
    # the direction moves off the bounds of W where (C' residual) > 0, only there
    leave = (C.T @ residual)[: W.size]
    return np.flatnonzero(leave > DUAL_TOL * (1.0 + scale) * max(1.0, float(np.abs(leave).max())))
