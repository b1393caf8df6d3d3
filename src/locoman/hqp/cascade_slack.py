"""An inequality level's slack QP solved by the cascade's compiled active set
(`locoman.hqp.cascade_core.active_set`) instead of DAQP, assembled in the same compiled call
(numba, ``cache=True``; imported on first use, like `locoman.hqp.cascade_core`).

The QP of `locoman.hqp.cascade_state._Cascade.inequality`, in the freedom left (dz (k,)):
``min ||M_eq dz - r_eq||^2 + ||s||^2`` s.t. ``lo_i - A_i x <= M_i dz + s <= up_i - A_i x``
(slack s (mi,) on the inequality rows) and the hard constraints ``lo <= C (x + Z dz) <= up``.
It is a bounded least squares in ``y = (dz, s)``: ``E = [[M_eq, 0], [0, I]]``, ``f = (r_eq,
0)``, constraint rows ``[[C Z, 0], [M_i, I]]``. The start ``dz = 0``, ``s = clip(0, lo_i -
A_i x, up_i - A_i x)`` is feasible; its working set is the constraints active there (within
``FEAS_TOL (1 + |side|)`` of a side). The optimal slack is unique (the cost is strictly convex
in ``(M_eq dz, s)``), so which optimal dz is returned does not change what the level fixes.
"""

from __future__ import annotations

import numba
import numpy as np

from locoman.hqp.cascade_core import OPTIMAL, active_set


@numba.njit(cache=True)
def _clip(v: float, lo: float, up: float) -> float:
    """``np.minimum(np.maximum(v, lo), up)`` of one value, NaN and signed zeros alike."""
    low = v if v >= lo or np.isnan(v) else lo
    return low if low <= up or np.isnan(low) else up


@numba.njit(cache=True)
def slack_qp(
    M: np.ndarray,
    ax: np.ndarray,
    lo: np.ndarray,
    up: np.ndarray,
    equal: np.ndarray,
    hard_lo: np.ndarray,
    hard_up: np.ndarray,
    cx: np.ndarray,
    CZ: np.ndarray,
    work_limit: float,
    feas_tol: float,
    dual_tol: float,
    rank_tol: float,
) -> tuple[np.ndarray, int, bool]:
    """dz (k,) of the slack QP above, the active set's iterations, and whether it is the
    optimum (False when the compiled active set fails: its working set degenerates, or it
    runs out of iterations or work).

    Args:
        M: (m, k) the level's rows in the freedom left (``A Z``).
        ax: (m,) ``A x``.
        lo, up: (m,) the level's sides.
        equal: (m,) the pinned rows (``lo == up``), which go to the cost.
        hard_lo, hard_up: (p,) the sides of the hard constraints.
        cx, CZ: (p,) ``C x`` and (p, k) ``C Z`` of the hard constraints (p = 0 without them).
        work_limit: the active set's multiply-adds (`cascade_core.active_set`'s count),
            its first iteration's included (a failure at once when that alone exceeds it).
        feas_tol: a side is active within ``feas_tol (1 + |side|)``.
    """
    m, k = M.shape
    p = CZ.shape[0]
    me = 0
    for r in range(m):
        if equal[r]:
            me += 1
    mi = m - me
    nv = k + mi
    E = np.zeros((me + mi, nv))
    f = np.zeros(me + mi)
    C = np.zeros((p + mi, nv))
    C[:p, :k] = CZ
    c_lo = np.empty(p + mi)
    c_up = np.empty(p + mi)
    c0 = np.empty(p + mi)
    c_lo[:p] = hard_lo
    c_up[:p] = hard_up
    c0[:p] = cx
    y0 = np.zeros(nv)
    e, s = 0, 0
    for r in range(m):
        if equal[r]:
            E[e, :k] = M[r]
            f[e] = lo[r] - ax[r]
            e += 1
            continue
        E[me + s, k + s] = 1.0
        C[p + s, :k] = M[r]
        C[p + s, k + s] = 1.0
        s_lo, s_up = lo[r] - ax[r], up[r] - ax[r]
        c_lo[p + s], c_up[p + s] = s_lo, s_up
        c0[p + s] = y0[k + s] = _clip(0.0, s_lo, s_up)
        s += 1
    work = np.empty(p + mi, dtype=np.int64)
    at_up = np.empty(p + mi, dtype=np.bool_)
    w = 0
    for c in range(p + mi):
        lo_c, up_c, v = c_lo[c], c_up[c], c0[c]
        # -inf + inf on free sides: NaN, never active
        if lo_c + feas_tol * (1.0 + abs(lo_c)) >= v or up_c - feas_tol * (1.0 + abs(up_c)) <= v:
            work[w] = c
            w += 1
        at_up[c] = abs(up_c - v) < abs(v - lo_c)
    if nv * w * w + (me + mi) * nv * w + (p + mi) * nv > work_limit:
        return y0[:k], 0, False  # even its first iteration would cost more: DAQP's
    y, status, iterations = active_set(
        E,
        f,
        C,
        c0,
        c_lo,
        c_up,
        y0,
        work[:w],
        at_up,
        2 * (p + mi) + k + 10,
        dual_tol,
        rank_tol,
        work_limit,
    )
    return y[:k].copy(), iterations, status == OPTIMAL
