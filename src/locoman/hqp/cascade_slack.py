"""An inequality level's slack QP solved by the cascade's compiled active set
(`locoman.hqp.cascade_core.active_set`) instead of DAQP.

The QP of `locoman.hqp.cascade_state._Cascade.inequality`, in the freedom left (dz (k,)):
``min ||M_eq dz - r_eq||^2 + ||s||^2`` s.t. ``lo_i - A_i x <= M_i dz + s <= up_i - A_i x``
(slack s (mi,) on the inequality rows) and the hard constraints ``lo <= C (x + Z dz) <= up``.
It is a bounded least squares in ``y = (dz, s)``: ``E = [[M_eq, 0], [0, I]]``, ``f = (r_eq,
0)``, constraint rows ``[[C Z, 0], [M_i, I]]``. The start ``dz = 0``, ``s = clip(0, lo_i -
A_i x, up_i - A_i x)`` is feasible; its working set is the constraints active there. The
optimal slack is unique (the cost is strictly convex in ``(M_eq dz, s)``), so which optimal
dz is returned does not change what the level fixes.
"""

from __future__ import annotations

import numpy as np

from locoman.hqp.cascade_algebra import DUAL_TOL, RANK_TOL, _Hard, _margin
from locoman.hqp.level import FloatArray


def slack_active_set(
    M: FloatArray,
    ax: FloatArray,
    lo: FloatArray,
    up: FloatArray,
    equal: np.ndarray,
    hard: _Hard | None,
    cx: FloatArray,
    CZ: FloatArray,
    work_limit: float,
) -> tuple[FloatArray, int] | None:
    """dz (k,) of the slack QP above and the active set's iterations, or None when the
    compiled active set fails (its working set degenerates, or it runs out of iterations or
    work).

    Args:
        M: (m, k) the level's rows in the freedom left (``A Z``).
        ax: (m,) ``A x``.
        lo, up: (m,) the level's sides.
        equal: (m,) the pinned rows (``lo == up``), which go to the cost.
        hard: the hard constraints, or None.
        cx, CZ: (p,) ``C x`` and (p, k) ``C Z`` of the hard constraints (p = 0 without them).
        work_limit: the active set's multiply-adds (`cascade_core.active_set`'s count),
            its first iteration's included (None at once when that alone exceeds it).
    """
    from locoman.hqp import cascade_core as core

    ineq = ~equal
    Me, Mi = M[equal], M[ineq]
    me, mi = Me.shape[0], Mi.shape[0]
    k = M.shape[1]
    p = CZ.shape[0]
    E = np.zeros((me + mi, k + mi))
    E[:me, :k] = Me
    E[me:, k:] = np.eye(mi)
    f = np.zeros(me + mi)
    f[:me] = lo[equal] - ax[equal]
    C = np.zeros((p + mi, k + mi))
    C[:p, :k] = CZ
    C[p:, :k] = Mi
    C[p:, k:] = np.eye(mi)
    s_lo, s_up = lo[ineq] - ax[ineq], up[ineq] - ax[ineq]
    s0 = np.minimum(np.maximum(0.0, s_lo), s_up)
    c_lo = s_lo if hard is None else np.concatenate((hard.lo, s_lo))
    c_up = s_up if hard is None else np.concatenate((hard.up, s_up))
    c0 = np.concatenate((cx, s0))
    with np.errstate(invalid="ignore"):  # -inf + inf on free sides: nan, never active
        active = (c_lo + _margin(c_lo) >= c0) | (c_up - _margin(c_up) <= c0)
        at_up = np.abs(c_up - c0) < np.abs(c0 - c_lo)
    work = np.flatnonzero(active)
    w, nv = work.shape[0], k + mi
    if nv * w * w + (me + mi) * nv * w + (p + mi) * nv > work_limit:
        return None  # even its first iteration would cost more: DAQP's
    y0 = np.zeros(k + mi)
    y0[k:] = s0
    y, status, iterations = core.active_set(
        E,
        f,
        C,
        c0,
        c_lo,
        c_up,
        y0,
        work.astype(np.int64),
        at_up,
        2 * (p + mi) + k + 10,
        DUAL_TOL,
        RANK_TOL,
        work_limit,
    )
    return (y[:k], iterations) if status == core.OPTIMAL else None
