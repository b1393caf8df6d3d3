"""The cascade's equality levels in one compiled call each (numba, ``cache=True``): a run of
consecutive equality levels met at once (`locoman.hqp.cascade_core.meet_run`) or, when not
even its first level can be, that level alone by least squares (`equality_level`), so a run
that fails costs no second call.

`equality_level` is the level-by-level path of `locoman.hqp.cascade_state._Cascade.equality`
for a level that is not a full-column-rank tall system (those take the normal equations
there). In the freedom left (``x + Z dz``, Z (n, k)) the level is ``min ||M dz - r||^2``
(M = A Z (m, k)). One pivoted QR of ``M'`` gives its rank, the min-norm least-squares step
and the rotated basis ``Z Q`` whose last ``k - rank`` columns are the new Z. When that step breaks a
hard constraint ``lo <= C x <= up`` and the level leaves freedom (rank < k), the compiled
active set (`locoman.hqp.cascade_core.active_set`) runs from x on the constraints active
there, within a work limit. What this call cannot finish (a full-rank level under broken
constraints, or an active set that fails) it hands back: the caller solves the bounded least
squares by DAQP (`_Cascade._least_squares`) and keeps the new Z.
"""

from __future__ import annotations

import numba
import numpy as np

from locoman.hqp.cascade_core import (
    OPTIMAL,
    _coefficients,
    _factor,
    _met,
    _rotate,
    active_set,
    meet_run,
)

LEAST_SQUARES, ACTIVE_SET, NEEDS_QP = 0, 1, 2  # how `equality_level` met the level


@numba.njit(cache=True)
def equality_level(
    M: np.ndarray,
    r: np.ndarray,
    x: np.ndarray,
    Z: np.ndarray,
    C: np.ndarray,
    CZ: np.ndarray,
    sides: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray],
    max_iter: int,
    dual_tol: float,
    rank_tol: float,
    work_limit: float,
) -> tuple[np.ndarray, np.ndarray, int, int, int]:
    """The level ``min ||M dz - r||^2`` (M (m, k), r (m,)) at x (n,) in the basis Z (n, k), C
    order, under ``lo <= C x <= up`` (C (p, n), ``CZ = C Z``; ``sides``: lo, up, their
    tolerance bands lo_tol, up_tol, and the activity thresholds lo_act, up_act of
    `locoman.hqp.cascade_algebra._Hard`).

    Returns (x (n,) after the level, the new basis (n, k - rank), rank, how: `LEAST_SQUARES`,
    `ACTIVE_SET` or `NEEDS_QP` (x unchanged: the caller's DAQP), active-set iterations). The
    active set starts at dz = 0 and stops after ``max_iter`` iterations or ``work_limit``
    multiply-adds after its first iteration."""
    lo, up, lo_tol, up_tol, lo_act, up_act = sides
    k = M.shape[1]
    B, tau, perm, rank = _factor(M, rank_tol)
    if rank == 0:
        return x, Z, 0, LEAST_SQUARES, 0
    ZQ = Z.copy()
    _rotate(ZQ, B, tau)
    y = _coefficients(B, perm, rank, r)
    x_ls = x.copy()
    for i in range(x.shape[0]):
        for j in range(rank):
            x_ls[i] += ZQ[i, j] * y[j]
    rest = np.ascontiguousarray(ZQ[:, rank:])
    if _met(C, x_ls, lo_tol, up_tol):
        return x_ls, rest, rank, LEAST_SQUARES, 0
    if rank == k:
        return x, rest, rank, NEEDS_QP, 0
    cx = C @ x
    at_up = up_act <= cx
    work = np.flatnonzero((lo_act >= cx) | at_up).astype(np.int64)
    dz, status, iterations = active_set(
        M,
        r,
        CZ,
        cx,
        lo,
        up,
        np.zeros(k),
        work,
        at_up,
        max_iter,
        dual_tol,
        rank_tol,
        work_limit,
    )
    if status != OPTIMAL:
        return x, rest, rank, NEEDS_QP, iterations
    return x + Z @ dz, rest, rank, ACTIVE_SET, iterations


@numba.njit(cache=True)
def equality_run(
    M: np.ndarray,
    rhs: np.ndarray,
    ends: np.ndarray,
    x: np.ndarray,
    Z: np.ndarray,
    C: np.ndarray,
    CZ: np.ndarray,
    sides: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray],
    rounds: int,
    max_iter: int,
    dual_tol: float,
    rank_tol: float,
    work_limit: float,
) -> tuple[int, np.ndarray, np.ndarray, int, int, int, np.ndarray, np.ndarray]:
    """A run of equality levels (rows ``M dz = rhs``, M (m, k) in the basis Z (n, k) at x;
    level i ends at row ``ends[i]``; hard constraints and arguments as `equality_level`,
    ``rounds`` clamp rounds of `meet_run`).

    Returns (levels met, x (n,), the new basis, rank, how, active-set iterations, and the QR
    of M' of `meet_run`): the longest prefix met exactly at once (how `ACTIVE_SET` when
    clamped onto hard constraints, rank its rows; the basis is left to the caller, which
    rotates Z by the QR's first ``rank`` reflectors through LAPACK, as before this call
    existed: Z (n, 0) here), or, with 0 levels met, the first level alone by
    `equality_level`."""
    lo, up, lo_tol, up_tol, _, _ = sides
    met, clamped, x_met, B, tau = meet_run(
        M, rhs, ends, x, Z, C, CZ, (lo, up, lo_tol, up_tol), rounds, rank_tol
    )
    if met:
        how = ACTIVE_SET if clamped else LEAST_SQUARES
        return met, x_met, Z[:, :0].copy(), ends[met - 1], how, 0, B, tau
    first = ends[0]
    x_new, rest, rank, how, iterations = equality_level(
        M[:first], rhs[:first], x, Z, C, CZ, sides, max_iter, dual_tol, rank_tol, work_limit
    )
    return 0, x_new, rest, rank, how, iterations, B, tau
