"""An inequality level's slack QP assembled in one compiled call (`locoman.hqp.cascade_slack`)
gives, bit for bit, what its assembly in numpy gave (the code before session 14, kept here as
the reference): the same E, f, constraint rows, sides, start and working set handed to the
same compiled active set, on random draws (pinned, one-sided, two-sided and free rows; hard
constraints with infinite sides; starts on a side)."""

import numpy as np
import pytest

from locoman.hqp import cascade_core as core
from locoman.hqp import cascade_slack
from locoman.hqp.cascade_algebra import DUAL_TOL, FEAS_TOL, RANK_TOL, _Hard, _margin


def _numpy_assembly(M, ax, lo, up, equal, hard, cx, CZ, work_limit):
    """The slack QP as `cascade_slack.slack_active_set` assembled it in numpy (session 13)."""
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
    with np.errstate(invalid="ignore"):
        active = (c_lo + _margin(c_lo) >= c0) | (c_up - _margin(c_up) <= c0)
        at_up = np.abs(c_up - c0) < np.abs(c0 - c_lo)
    work = np.flatnonzero(active)
    w, nv = work.shape[0], k + mi
    if nv * w * w + (me + mi) * nv * w + (p + mi) * nv > work_limit:
        return None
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


def _draw(rng):
    """A level's rows in the freedom left (M (m, k), A x, sides, pinned mask) and hard
    bounds on n variables seen through an orthonormal basis Z (n, k)."""
    n = int(rng.integers(3, 16))
    k = int(rng.integers(1, n + 1))
    m = int(rng.integers(1, 10))
    M = rng.standard_normal((m, k))
    ax = rng.standard_normal(m)
    centre = ax + rng.standard_normal(m)
    lo, up = centre - rng.uniform(0.0, 1.0, m), centre + rng.uniform(0.0, 1.0, m)
    kind = rng.integers(0, 5, m)
    lo[kind == 0] = -np.inf
    up[kind == 1] = np.inf
    lo[kind == 2] = up[kind == 2] = centre[kind == 2]
    on_side = kind == 3  # A x exactly on a side: active at the start
    lo[on_side] = ax[on_side]
    hard, cx, CZ = None, np.zeros(0), np.zeros((0, k))
    if rng.random() < 0.8:
        Z = np.linalg.qr(rng.standard_normal((n, n)))[0][:, :k]
        x = rng.uniform(-1.0, 1.0, n)
        b_lo, b_up = x - rng.uniform(0.0, 0.5, n), x + rng.uniform(0.0, 0.5, n)
        b_lo[rng.random(n) < 0.3] = -np.inf
        b_up[rng.random(n) < 0.3] = np.inf
        tight = rng.random(n) < 0.3
        b_up[tight] = x[tight]
        hard = _Hard(np.eye(n), b_lo, b_up, np.arange(n))
        cx, CZ = hard.times(x), np.ascontiguousarray(hard.times(Z))
    return M, ax, lo, up, lo == up, hard, cx, CZ


@pytest.mark.parametrize("seed", range(40))
def test_the_compiled_assembly_is_the_numpy_one_bit_for_bit(seed):
    rng = np.random.default_rng(seed)
    M, ax, lo, up, equal, hard, cx, CZ = _draw(rng)
    work_limit = np.inf if seed % 4 else 50.0  # some draws over the budget at once
    expected = _numpy_assembly(M, ax, lo, up, equal, hard, cx, CZ, work_limit)
    lo_h, up_h = (np.zeros(0), np.zeros(0)) if hard is None else (hard.lo, hard.up)
    dz, iterations, optimal = cascade_slack.slack_qp(
        M, ax, lo, up, equal, lo_h, up_h, cx, CZ, work_limit, FEAS_TOL, DUAL_TOL, RANK_TOL
    )
    assert optimal == (expected is not None)
    if expected is not None:
        assert iterations == expected[1]
        assert dz.tobytes() == expected[0].tobytes()
