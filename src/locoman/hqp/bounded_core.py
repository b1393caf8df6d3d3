"""The compiled active set of `locoman.hqp.bounded` (numba): targets, certificates and bound
changes of one solve in one call.

The same method as `locoman.hqp.bounded.active_set`, with the same tolerances: the target
``t(W)`` of a working set is the null-space cascade on the free variables (one pivoted QR of
``(A_i Z)'`` per level, its reflectors applied to the basis ``Z`` in place: the freedom left
is a column range of one array, narrowed level by level); the certificate is
`locoman.hqp.certificate`'s KKT check (the null spaces of the levels over every variable,
computed once per solve, then a nonnegative least squares per level with a gradient). The
second warm working set is tried at once when the first round fails, as `active_set` tries
its alternatives (DAQP's proposal is not: when this loop does not certify, `solve_bounded`
runs the Python one with it). Imports numba: imported by `solve_bounded` on its first call.
"""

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
    row_space_qr,
    solve_r_transposed,
)

# numba reads these as compile-time constants
_RANK, _FEAS, _DUAL, _EXACT, _STAT = RANK_TOL, FEAS_TOL, DUAL_TOL, EXACT_TOL, STATIONARITY_TOL


@numba.njit(cache=True, fastmath=FAST)
def _target(A, b, starts, x, held, bases, dims, want):
    """``t(W)`` (n,): the levels' lexicographic minimum-norm optimum with the ``held``
    variables at their values in x. The levels' rows are rotated into the freedom left
    (``P = A_F Z``, each level's reflectors applied to the rows below it); x is rebuilt from
    the coordinates each level fixed. ``want``: ``bases[i, :, :dims[i]]`` receives the basis
    of ``null(A_{<i})`` on the free variables (i = levels: of every level), as it does
    when nothing is held and ``dims[0] < 0`` (not known yet)."""
    m, n = A.shape
    levels = starts.size - 1
    free = np.flatnonzero(~held)
    nf = free.size
    want = want or (nf == n and dims[0] < 0)  # nothing held: the certificate's bases too
    P = np.empty((m, nf))
    rhs = b.copy()
    for q in range(m):
        for p in range(nf):
            P[q, p] = A[q, free[p]]
        for p in range(n):
            if held[p]:
                rhs[q] -= A[q, p] * x[p]
    Z = np.eye(nf) if want else np.empty((0, 0))
    Y = np.zeros(nf)  # the coordinates fixed so far, in the rotated basis
    tau, perm = np.empty(m), np.empty(m, dtype=np.int64)
    offs, ranks = np.zeros(levels, dtype=np.int64), np.zeros(levels, dtype=np.int64)
    res = np.empty(m)
    off = 0
    for i in range(levels):
        k = nf - off
        if want:
            dims[i] = k
            bases[i, :nf, :k] = Z[:, off:]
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
        Y[off : off + rank] = y
        apply_right(P, e, m, P, s, off, k, tau[s:], rank)
        if want:
            apply_right(Z, 0, nf, P, s, off, k, tau[s:], rank)
        offs[i], ranks[i] = off, rank
        off += rank
    if want:
        dims[levels] = nf - off
        bases[levels, :nf, : nf - off] = Z[:, off:]
    for i in range(levels - 1, -1, -1):  # x = Z Y: each level's Q, the last level's first
        if ranks[i]:
            apply_q(Y, P, starts[i], offs[i], nf - offs[i], tau[starts[i] :], ranks[i])
    out = x.copy()
    for p in range(nf):
        out[free[p]] = Y[p]
    return out


@numba.njit(cache=True)
def _certify(A, b, starts, x, held, upper, lb, ub, bases, dims):
    """`locoman.hqp.certificate.certify` at x for the working set ``held`` (n,) at the sides
    ``upper``: (optimal, release, worst), release (n,) the held bounds that the improving
    direction of the first failing level leaves (none: no direction found), worst the one it
    leaves fastest (-1: none)."""
    m, n = A.shape
    levels = starts.size - 1
    if dims[0] < 0:  # the bases, once per solve, when a certificate first needs them
        _target(A, b, starts, x, np.zeros(n, dtype=np.bool_), bases, dims, True)
    release = np.zeros(n, dtype=np.bool_)
    index = np.flatnonzero(held)
    w = index.size
    pinned = 0
    for c in range(w):
        if lb[index[c]] == ub[index[c]]:
            pinned += 1
    residual = np.empty(m)
    for q in range(m):
        t = -b[q]
        for p in range(n):
            t += A[q, p] * x[p]
        residual[q] = t
    g = np.empty(n)
    for i in range(levels + 1):
        if i < levels:
            g[:] = 0.0
            for q in range(starts[i], starts[i + 1]):
                for p in range(n):
                    g[p] += A[q, p] * residual[q]
        else:
            g[:] = x  # the minimum norm, below every level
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
            return False, release, -1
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
        res = ng + C @ mu
        if np.abs(res).max() <= tol:
            continue
        leave = C[:, :w].T @ res
        bar = _DUAL * (1.0 + scale) * max(1.0, np.abs(leave).max())
        for c in range(w):
            release[index[c]] = leave[c] > bar
        worst = index[np.argmax(leave)]
        return False, release, worst if release[worst] else -1
    return True, release, -1


@numba.njit(cache=True)
def _jumps(A, b, starts, lb, ub, held, upper, bases, dims, count):
    """At most ``count`` targets from the working set ``held`` / ``upper`` (updated in place),
    each joined by every bound its target crosses (at the side crossed), or, when it crosses
    none, left by the bound its certificate releases fastest: (True, x) at a target proven optimal,
    else (False, .); and the targets computed. A guess: several bounds change per target,
    nothing proves it ends."""
    n = A.shape[1]
    x = np.zeros(n)
    for tries in range(1, count + 1):
        for p in range(n):
            x[p] = (ub[p] if upper[p] else lb[p]) if held[p] else 0.0
        t = _target(A, b, starts, x, held, bases, dims, False)
        crossed = False
        for p in range(n):
            if t[p] > ub[p] + _FEAS * (1.0 + abs(ub[p])):
                held[p], upper[p], crossed = True, True, True
            elif t[p] < lb[p] - _FEAS * (1.0 + abs(lb[p])):
                held[p], upper[p], crossed = True, False, True
        if crossed:
            continue
        x = np.minimum(np.maximum(t, lb), ub)
        ok, _, worst = _certify(A, b, starts, x, held, upper, lb, ub, bases, dims)
        if ok:
            return True, x, tries
        if worst < 0:
            return False, x, tries
        held[worst] = False
    return False, x, count


@numba.njit(cache=True)
def _primal(A, b, starts, lb, ub, x0, held, upper, bases, dims, max_rounds):
    """`locoman.hqp.bounded.active_set`'s steps from the working set ``held`` / ``upper``
    (updated in place) and the point x0: (optimal, x, rounds)."""
    n = A.shape[1]
    x = np.minimum(np.maximum(x0, lb), ub)
    for p in range(n):
        if held[p]:
            x[p] = ub[p] if upper[p] else lb[p]
    for rounds in range(1, max_rounds + 1):
        t = _target(A, b, starts, x, held, bases, dims, False)
        d = t - x
        block, alpha = -1, np.inf  # t within the bounds: nothing blocks the step
        if np.any(t > ub) or np.any(t < lb):
            for p in range(n):
                if held[p] or abs(d[p]) <= 1e-15 * (1.0 + abs(x[p])):
                    continue
                ratio = (ub[p] - x[p]) / d[p] if d[p] > 0.0 else (lb[p] - x[p]) / d[p]
                if ratio < alpha:
                    block, alpha = p, ratio
        if alpha < 1.0:  # a bound on the way joins the working set
            x = x + max(alpha, 0.0) * d
            held[block], upper[block] = True, d[block] > 0.0
            x[block] = ub[block] if upper[block] else lb[block]
            continue
        x = np.minimum(np.maximum(t, lb), ub)
        ok, release, _ = _certify(A, b, starts, x, held, upper, lb, ub, bases, dims)
        if ok:
            return True, x, rounds
        if not release.any():
            return False, x, rounds
        held &= ~release
    return False, x, max_rounds


@numba.njit(cache=True)
def active_set_core(A, b, starts, lb, ub, x0, held, upper, alt_held, alt_upper, jumps, rounds):
    """`locoman.hqp.bounded.active_set` compiled, from the working set ``held`` (n,) at the
    sides ``upper`` and the point x0 (n,): first at most ``jumps`` targets of `_jumps`, then
    the working set ``alt_*`` (none held: not tried), then at most ``rounds`` primal steps
    from ``held``. Returns (x, held, upper, targets, optimal, violations), the levels'
    squared residuals (levels,)."""
    n = A.shape[1]
    levels = starts.size - 1
    bases = np.zeros((levels + 1, n, n))
    dims = np.full(levels + 1, -1, dtype=np.int64)  # not known yet
    for p in range(n):  # no bound held at an infinite side
        if held[p] and not np.isfinite(ub[p] if upper[p] else lb[p]):
            held[p] = False
        if alt_held[p] and not np.isfinite(ub[p] if alt_upper[p] else lb[p]):
            alt_held[p] = False
    work, side = held.copy(), upper.copy()
    optimal, x, targets = _jumps(A, b, starts, lb, ub, work, side, bases, dims, jumps)
    if not optimal and alt_held.any():
        work, side = alt_held.copy(), alt_upper.copy()
        optimal, x, tries = _jumps(A, b, starts, lb, ub, work, side, bases, dims, 1)
        targets += tries
    if not optimal:
        work, side = held, upper
        optimal, x, steps = _primal(A, b, starts, lb, ub, x0, work, side, bases, dims, rounds)
        targets += steps
    violations = np.zeros(levels)
    for i in range(levels):
        for q in range(starts[i], starts[i + 1]):
            v = -b[q]
            for p in range(n):
                v += A[q, p] * x[p]
            violations[i] += v * v
    return x, work, side, targets, optimal, violations
