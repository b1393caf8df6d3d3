"""The numerical pieces of Kanoun's cascade (`locoman.hqp.cascade`): tolerances, DAQP's
options, rank-revealing QR and least-squares helpers, the stacked hard constraints.

Tolerances (in the unit of the rows, or of x):

* ``RANK_TOL`` 1e-10: a pivot ``|R_jj|`` of a QR below ``1e-10 * max(1, |R_00|)`` (pivoted)
  or ``1e-10 * max(1, max |R_jj|)`` (unpivoted) marks a row dependent on the rows before it
  (redundant, or already fixed above).
* ``FEAS_TOL`` 1e-9: a constraint counts as met, or as active, within ``1e-9 * (1 + |side|)``
  (an inequality level as met within ``1e-9 * (1 + max |A x|)``).
* ``DUAL_TOL`` 1e-9: an active constraint whose multiplier has the wrong sign beyond
  ``1e-9 * max(1, max |multiplier|)`` is released.
* ``VIOLATED_TOL`` 1e-6: an inequality row whose achieved violation exceeds it is fixed as an
  equality; below it the row stays an inequality widened to its achieved value, which is exact
  too (only larger): the threshold changes the speed, never the answer.
* ``NORMAL_EQ_RATIO`` 1e-3: a level that takes all the freedom left is solved by its normal
  equations when the pivots of their Cholesky factor are within this ratio (condition number
  of M at most about 1e3, relative error near 1e-10 at worst), else by a QR of M.
* ``COLD_WORK`` 2e5 multiply-adds: the compiled active set (`locoman.hqp.cascade_core`) runs
  from x on a rank-deficient bounded least squares or an inequality level's slack QP until
  it has spent this much after its first iteration (0.2 to 0.5 ms here, about a DAQP QP of
  20 to 60 variables), then DAQP takes the level. A speed choice, set on `locoman bench
  hqp`'s hierarchies: both ways are exact.
* DAQP: ``primal_tol`` 1e-8. Semi-definite QPs (free directions carry no cost) use DAQP's
  proximal iterations, which are exact (``eps_prox`` 1e-2, stationarity ``eta_prox`` 1e-10);
  a QP regularized by ``POLISH_REG`` 1e-8 (relative) only proposes a working set. A QP reported
  infeasible is solved once more with the hard constraints loosened by ``FEAS_TOL`` (round-off
  in what the levels above fixed).
"""

from __future__ import annotations

from functools import cache
from types import ModuleType

import numpy as np
from numpy.typing import NDArray
from scipy.linalg import lapack

from locoman.hqp.level import FloatArray

BoolArray = NDArray[np.bool_]
IntArray = NDArray[np.intp]

RANK_TOL = 1e-10
FEAS_TOL = 1e-9
DUAL_TOL = 1e-9
VIOLATED_TOL = 1e-6
POLISH_REG = 1e-8
NORMAL_EQ_RATIO = 1e-3
CLAMP_ROUNDS = 4
COLD_WORK = 2e5
DAQP_INF = 1e30
DAQP_CONVEX = {"primal_tol": 1e-8, "eps_prox": 0.0, "iter_limit": 20_000}
DAQP_PROX = {"primal_tol": 1e-8, "eta_prox": 1e-10, "eps_prox": 1e-2, "iter_limit": 20_000}
DAQP_EXIT = {
    -1: "infeasible",
    -2: "cycling",
    -3: "unbounded",
    -4: "iteration limit",
    -5: "nonconvex",
    -6: "overdetermined initial active set",
    -7: "time limit",
}

_dgeqp3, _dgeqrf, _dormqr = lapack.dgeqp3, lapack.dgeqrf, lapack.dormqr
_dtrtrs, _dgels, _dpotrf, _dpotrs = lapack.dtrtrs, lapack.dgels, lapack.dpotrf, lapack.dpotrs


@cache
def cascade_core() -> ModuleType:
    """`locoman.hqp.cascade_core`, imported on its first use (it imports numba)."""
    from locoman.hqp import cascade_core as core

    return core


def _margin(v: FloatArray) -> FloatArray:
    """``FEAS_TOL * (1 + |v|)`` (m,): the tolerance band of sides v (inf for infinite sides)."""
    return FEAS_TOL * (1.0 + np.abs(v))


def _rank(pivots: list[float]) -> int:
    """Leading pivots above ``RANK_TOL * max(1, |first|)`` (pivots of a pivoted QR)."""
    if not pivots:
        return 0
    tol = RANK_TOL * max(1.0, abs(pivots[0]))
    for j, p in enumerate(pivots):
        if abs(p) <= tol:
            return j
    return len(pivots)


class _RowSpace:
    """Rank-revealing QR of ``M'`` (k, m): ``M'[:, perm] = Q R``, with ``rank`` independent rows.

    ``Q`` (k, k) is kept as Householder reflectors: its first ``rank`` columns span the row
    space of M, the others its null space.
    """

    __slots__ = ("k", "perm", "qr", "rank", "reflectors", "tau")

    def __init__(self, M: FloatArray):
        m, k = M.shape
        self.k = k
        if m == 0 or k == 0:  # no row, or no freedom left
            self.qr = self.reflectors = np.zeros((k, m))
            self.tau, self.perm, self.rank = np.zeros(0), np.arange(m), 0
            return
        qr, jpvt, tau, _, _ = _dgeqp3(M.T)
        self.qr, self.tau, self.perm = qr, tau, jpvt - 1
        self.rank = _rank(qr.diagonal().tolist())
        self.reflectors = qr if m <= k else qr[:, :k]  # dormqr: one column per reflector

    def coefficients(self, r: FloatArray) -> FloatArray:
        """y (rank,) such that ``Q[:, :rank] y`` is the min-norm least-squares ``M dz = r``."""
        rank = self.rank
        rp = r[self.perm]
        if rank == rp.shape[0]:
            return _dtrtrs(self.qr, rp, lower=0, trans=1)[0]  # the leading (rank, rank) block
        L = np.triu(self.qr[:rank]).T  # (m, rank), full column rank: P'M Q1
        return _dgels(L, rp)[1][:rank]

    def apply(self, v: FloatArray, *, transpose: bool = False) -> FloatArray:
        """``Q v`` (or ``Q' v``) for v (k,)."""
        if self.rank == 0:
            return v
        out = _dormqr(
            "L", "T" if transpose else "N", self.reflectors, self.tau, v[:, None], 64 * self.k + 64
        )[0]
        return out[:, 0]

    def rotate(self, Z: FloatArray) -> FloatArray:
        """``Z Q`` for Z (n, k) (Fortran order)."""
        if self.rank == 0:
            return Z
        return _dormqr("R", "N", self.reflectors, self.tau, Z, 64 * Z.shape[0] + 64)[0]


def _independent(qr: FloatArray) -> bool:
    """True when an unpivoted QR has no pivot below ``RANK_TOL * max(1, max |R_jj|)``."""
    pivots = [abs(p) for p in qr.diagonal().tolist()]
    return min(pivots) > RANK_TOL * max(1.0, max(pivots))


def _tall_solve(M: FloatArray, r: FloatArray) -> FloatArray | None:
    """Least squares ``M dz = r`` (M (m, k), m >= k) when M has full column rank; None when it
    has not. Normal equations when their Cholesky factor is well conditioned (pivot ratio
    above ``NORMAL_EQ_RATIO``, so a relative error near 1e-10 at worst), else QR of M."""
    chol, info = _dpotrf(M.T @ M)
    if info == 0:
        pivots = chol.diagonal().tolist()
        if min(pivots) > NORMAL_EQ_RATIO * max(pivots):
            return _dpotrs(chol, M.T @ r)[0]
    qr, tau, _, _ = _dgeqrf(M)
    if not _independent(qr):
        return None
    k = M.shape[1]
    c = _dormqr("L", "T", qr, tau, r[:, None], 64 * k + 64)[0]
    return _dtrtrs(qr, c[:k, 0])[0]  # the leading (k, k) block


def _exact_step(S: FloatArray, t: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray] | None:
    """Min-norm dz (k,) with ``S dz = t`` for S (m, k), m <= k, of full row rank (QR of S');
    returns (dz, reflectors, tau), or None when S is not of full row rank."""
    qr, tau, _, _ = _dgeqrf(S.T)
    if not _independent(qr):
        return None
    m, k = S.shape
    y = np.zeros(k)
    y[:m] = _dtrtrs(qr, t, lower=0, trans=1)[0]  # R' y = t, R the leading (m, m) block
    return _dormqr("L", "N", qr, tau, y[:, None], 64 * k + 64)[0][:, 0], qr, tau


class _Hard:
    """Stacked hard constraints ``lo <= C x <= up`` (C (p, n)) with their tolerance bands: a
    value is met above ``lo_tol``, and active at its lower side below ``lo_act = lo + margin``
    (at its upper side above ``up_act``). The first ``len(bounds)`` rows of C are the rows of
    the identity at ``bounds`` (the variables' bounds): `times` picks them instead of
    multiplying. ``sides`` holds (lo, up, lo_tol, up_tol, lo_act, up_act) as contiguous float
    arrays, the form the compiled levels (`locoman.hqp.cascade_level`) take."""

    __slots__ = (
        "C",
        "bounds",
        "every",
        "kept",
        "lo",
        "lo_act",
        "lo_tol",
        "sides",
        "up",
        "up_act",
        "up_tol",
    )

    def __init__(self, C: FloatArray, lo: FloatArray, up: FloatArray, bounds: IntArray):
        lo, up = np.ascontiguousarray(lo, dtype=float), np.ascontiguousarray(up, dtype=float)
        self.C, self.lo, self.up, self.bounds = C, lo, up, bounds
        self.every = bounds.shape[0] == C.shape[1]  # every variable bounded, in order
        self.kept = C[bounds.shape[0] :]  # the rows kept from inequality levels
        bands = cascade_core().tolerance_bands(lo, up, FEAS_TOL)  # `_margin` of each side
        self.lo_tol, self.up_tol, self.lo_act, self.up_act = bands
        self.sides = (lo, up, *bands)

    def times(self, X: FloatArray) -> FloatArray:
        """``C X`` for X (n,) or (n, k): the bounds' rows picked from X (X itself when every
        variable is bounded and no row is kept: not a copy), the kept rows multiplied."""
        picked = X if self.every else X[self.bounds]
        if not self.kept.shape[0]:
            return picked
        return np.concatenate((picked, self.kept @ X))

    def met(self, x: FloatArray) -> bool:
        """True when x (n,) meets every constraint within its tolerance band."""
        v = self.times(x)
        return bool(np.maximum(self.lo_tol - v, v - self.up_tol).max() <= 0.0)
