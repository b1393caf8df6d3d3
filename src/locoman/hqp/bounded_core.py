"""The compiled active set of `locoman.hqp.bounded` (numba): targets, certificates and bound
changes of one solve in one call.

The same method as `locoman.hqp.bounded.active_set`, with the same tolerances: the target
``t(W)`` of a working set is the null-space cascade on the free variables (one pivoted QR of
``(A_i Z)'`` per level, its reflectors applied to the rows of the levels below: the freedom
left is a column range of those rows, narrowed level by level; no basis is formed); the
certificate is
`locoman.hqp.certificate`'s KKT check (the null spaces of the levels over every variable,
computed once per solve, then a nonnegative least squares per level with a gradient). The
second warm working set is tried at once when the first round fails, as `active_set` tries
its alternatives (`solve_bounded` passes DAQP's proposal as the first when asked; when this
loop does not certify, it runs the Python one). Imports numba: imported by `solve_bounded` on
its first call."""

from __future__ import annotations

import numba
import numpy as np

from locoman.hqp.cascade_algebra import DUAL_TOL, FEAS_TOL, RANK_TOL
from locoman.hqp.certificate import EXACT_TOL, STATIONARITY_TOL
from locoman.hqp.linalg_core import (
    FAST,
    apply_q,
    apply_right,
    lstsq_full_column,
    nnls,
    residuals,
    row_space_qr,
    solve_r_transposed,
)
from locoman.hqp.multipliers_core import certified

# numba reads these as compile-time constants
_RANK, _FEAS, _DUAL, _EXACT, _STAT = RANK_TOL, FEAS_TOL, DUAL_TOL, EXACT_TOL, STATIONARITY_TOL


@numba.njit(cache=True)
def _clip(v, lb, ub):
    """v (n,) clipped into ``[lb, ub]`` (a copy)."""
    out = v.copy()
    for p in range(v.size):
        out[p] = min(max(v[p], lb[p]), ub[p])
    return out


@numba.njit(cache=True)
def _outside(v, lb, ub):
    """True when some entry of v (n,) is outside ``[lb, ub]``."""
    for p in range(v.size):  # noqa: SIM110 (a loop numba compiles)
        if v[p] > ub[p] or v[p] < lb[p]:
            return True
    return False


@numba.njit(cache=True)
def _keep(bases, dims, i, Z, off):
    """``bases[i]`` <- the columns of Z from ``off`` on; ``dims[i]`` their count."""
    nf = Z.shape[0]
    dims[i] = nf - off
    for p in range(nf):
        for c in range(off, nf):
            bases[i, p, c - off] = Z[p, c]


@numba.njit(cache=True, fastmath=FAST)
def _target(A, b, starts, x, held, bases, dims, want):
    """``t(W)`` (n,): the levels' lexicographic minimum-norm optimum with the ``held``
    variables at their values in x. The levels' rows are rotated into the freedom left
    (``P = A_F Z``, each level's reflectors applied to the rows below it); x is rebuilt from
    the coordinates each level fixed. ``want``: ``bases[i, :, :dims[i]]`` receives the basis
    of ``null(A_{<i})`` on the free variables (i = levels: of every level).

    Returns ``(t, factors)``, ``factors`` what `multipliers_core.certified` reads: P (its
    levels' QR factors in place), perm, at (levels + 1,: the first column of each level's
    freedom, then the freedom left), ranks (levels,), Y (nf,: the coordinates of t's free
    part in the rotated basis)."""
    m, n = A.shape
    levels = starts.size - 1
    free = np.flatnonzero(~held)
    nf = free.size
    P = np.empty((m, nf))
    rhs = b.copy()
    for q in range(m):
        for p in range(nf):
            P[q, p] = A[q, free[p]]
        for p in range(n):
            if held[p]:
                rhs[q] -= A[q, p] * x[p]
    Z = np.eye(nf if want else 0)
    Y = np.zeros(nf)  # the coordinates fixed so far, in the rotated basis
    tau, perm = np.empty(m), np.empty(m, dtype=np.int64)
    offs, ranks = np.zeros(levels, dtype=np.int64), np.zeros(levels, dtype=np.int64)
    at = np.zeros(levels + 1, dtype=np.int64)
    res = np.empty(m)
    off = 0
    for i in range(levels):
        at[i] = off
        k = nf - off
        if want:
            _keep(bases, dims, i, Z, off)
        s, e = starts[i], starts[i + 1]
        r = e - s
        if k == 0 or r == 0:
            continue
        for q in range(s, e):  # the level's residual at the coordinates fixed above
            t = rhs[q]
            for c in range(off):
                t -= P[q, c] * Y[c]
            res[q] = t
        rank = row_space_qr(P, s, r, off, k, tau[s:], perm[s:], _RANK)
        if rank == 0:
            continue
        rp = np.empty(r)
        for q in range(r):
            rp[q] = res[s + perm[s + q]]
        if rank == r:
            y = solve_r_transposed(P, s, off, rp, r)
        else:  # (r, rank) lower trapezoidal: P' M Q1
            L = np.zeros((r, rank))
            for q in range(r):
                for c in range(min(q + 1, rank)):
                    L[q, c] = P[s + q, off + c]
            y = lstsq_full_column(L, rp)
        for c in range(rank):
            Y[off + c] = y[c]
        apply_right(P, e, m, P, s, off, k, tau[s:], rank)
        if want:
            apply_right(Z, 0, nf, P, s, off, k, tau[s:], rank)
        offs[i], ranks[i] = off, rank
        off += rank
    at[levels] = off
    if want:
        _keep(bases, dims, levels, Z, off)
    coordinates = Y.copy()
    for i in range(levels - 1, -1, -1):  # x = Z Y: each level's Q, the last level's first
        if ranks[i]:
            apply_q(Y, P, starts[i], offs[i], nf - offs[i], tau[starts[i] :], ranks[i])
    out = x.copy()
    for p in range(nf):
        out[free[p]] = Y[p]
    return out, (P, perm, at, ranks, coordinates)


@numba.njit(cache=True)
def _certify(A, b, starts, x, held, upper, lb, ub, bases, dims):
    """`locoman.hqp.certificate.certify` at x for the working set ``held`` (n,) at the sides
    ``upper``: (optimal, release), release (n,) the held bounds that the improving direction
    of the first failing level leaves (none: no direction found). ``bases`` and ``dims``:
    `_target`'s with nothing held."""
    n = A.shape[1]
    levels = starts.size - 1
    release = np.zeros(n, dtype=np.bool_)
    index = np.flatnonzero(held)
    w = index.size
    pinned = 0
    for c in range(w):
        if lb[index[c]] == ub[index[c]]:
            pinned += 1
    residual = residuals(A, b, x)
    g = np.empty(n)
    for i in range(levels + 1):
        for p in range(n):
            g[p] = 0.0 if i < levels else x[p]  # the minimum norm, below every level
        if i < levels:
            for q in range(starts[i], starts[i + 1]):
                for p in range(n):
                    g[p] += A[q, p] * residual[q]
        scale = 0.0
        for p in range(n):
            scale = max(scale, abs(g[p]))
        if scale <= _EXACT:
            continue
        d = dims[i]
        if d == 0:
            break  # nothing moves without changing a level above: the rest is optimal
        N = bases[i]
        ng = np.zeros(d)
        for p in range(n):
            for c in range(d):
                ng[c] += N[p, c] * g[p]
        tol = _STAT * (1.0 + scale)
        if w == 0:
            if np.abs(ng).max() <= tol:
                continue
            return False, release
        C = np.empty((d, w + pinned))  # nu = sign mu, mu >= 0 (both signs when pinned)
        extra = w
        for c in range(w):
            sign = 1.0 if upper[index[c]] else -1.0
            for r in range(d):
                C[r, c] = sign * N[index[c], r]
            if lb[index[c]] == ub[index[c]]:
                for r in range(d):
                    C[r, extra] = -C[r, c]
                extra += 1
        mu = nnls(C, -ng, 3 * (w + pinned) + 3)
        res = ng.copy()
        for r in range(d):
            for c in range(w + pinned):
                res[r] += C[r, c] * mu[c]
        if np.abs(res).max() <= tol:
            continue
        leave = np.zeros(w)  # the direction -N res moves bound c off its side where > 0
        for c in range(w):
            for r in range(d):
                leave[c] += C[r, c] * res[r]
        bar = _DUAL * (1.0 + scale) * max(1.0, np.abs(leave).max())
        for c in range(w):
            release[index[c]] = leave[c] > bar
        return False, release
    return True, release


@numba.njit(cache=True)
def _bases(A, b, starts, bases, dims):
    """`_target`'s bases with nothing held, once per solve (``dims[0] < 0``: not known)."""
    if dims[0] < 0:
        n = A.shape[1]
        _target(A, b, starts, np.zeros(n), np.zeros(n, dtype=np.bool_), bases, dims, True)


@numba.njit(cache=True)
def _try(A, b, starts, lb, ub, held, upper, bases, dims):
    """(True, x) when the target x of the working set ``held`` / ``upper`` is within the
    bounds (``FEAS_TOL``) and proven optimal; else (False, .)."""
    n = A.shape[1]
    x = np.zeros(n)
    for p in range(n):
        if held[p]:
            x[p] = ub[p] if upper[p] else lb[p]
    t, factors = _target(A, b, starts, x, held, bases, dims, False)
    for p in range(n):
        if t[p] > ub[p] + _FEAS * (1.0 + abs(ub[p])) or t[p] < lb[p] - _FEAS * (1.0 + abs(lb[p])):
            return False, t
    t = _clip(t, lb, ub)
    if certified(A, b, starts, t, held, upper, lb, ub, factors):
        return True, t
    _bases(A, b, starts, bases, dims)
    return _certify(A, b, starts, t, held, upper, lb, ub, bases, dims)[0], t


@numba.njit(cache=True)
def active_set_core(A, b, starts, lb, ub, x0, held, upper, alt_held, alt_upper, max_rounds):
    """`locoman.hqp.bounded.active_set` compiled: from the working set ``held`` (n,) at the
    sides ``upper`` (both updated in place) and the point x0 (n,), the working set ``alt_*``
    tried at once when the first round fails (none held: not tried). Returns (x, targets,
    optimal, violations), the levels' squared residuals (levels,)."""
    n = A.shape[1]
    levels = starts.size - 1
    bases = np.empty((levels + 1, n, n))  # `_keep` writes the columns `_certify` reads
    dims = np.full(levels + 1, -1, dtype=np.int64)  # not known yet
    alt = False
    for p in range(n):  # no bound held at an infinite side
        if held[p] and not np.isfinite(ub[p] if upper[p] else lb[p]):
            held[p] = False
        if alt_held[p] and not np.isfinite(ub[p] if alt_upper[p] else lb[p]):
            alt_held[p] = False
        alt = alt or alt_held[p]
    x = _clip(x0, lb, ub)
    for p in range(n):
        if held[p]:
            x[p] = ub[p] if upper[p] else lb[p]
    optimal, rounds = False, 0
    for rounds in range(1, max_rounds + 1):
        t, factors = _target(A, b, starts, x, held, bases, dims, False)
        block, alpha = -1, np.inf  # t within the bounds: nothing blocks the step
        if _outside(t, lb, ub):
            for p in range(n):
                d = t[p] - x[p]
                if held[p] or abs(d) <= 1e-15 * (1.0 + abs(x[p])):
                    continue
                ratio = (ub[p] - x[p]) / d if d > 0.0 else (lb[p] - x[p]) / d
                if ratio < alpha:
                    block, alpha = p, ratio
        release = np.zeros(n, dtype=np.bool_)
        if alpha >= 1.0:
            x = _clip(t, lb, ub)
            if certified(A, b, starts, x, held, upper, lb, ub, factors):
                optimal = True
                break
            _bases(A, b, starts, bases, dims)
            optimal, release = _certify(A, b, starts, x, held, upper, lb, ub, bases, dims)
            if optimal:
                break
        if rounds == 1 and alt:
            optimal, guess = _try(A, b, starts, lb, ub, alt_held, alt_upper, bases, dims)
            if optimal:
                for p in range(n):
                    held[p], upper[p] = alt_held[p], alt_upper[p]
                x, rounds = guess, 2
                break
        if alpha < 1.0:  # a bound on the way joins the working set
            step = max(alpha, 0.0)
            up = t[block] > x[block]
            for p in range(n):
                x[p] += step * (t[p] - x[p])
            held[block], upper[block] = True, up
            x[block] = ub[block] if up else lb[block]
            continue
        if not release.any():
            break
        for p in range(n):
            held[p] = held[p] and not release[p]
    violations = np.zeros(levels)
    for i in range(levels):
        for q in range(starts[i], starts[i + 1]):
            v = -b[q]
            for p in range(n):
                v += A[q, p] * x[p]
            violations[i] += v * v
    return x, rounds, optimal, violations
