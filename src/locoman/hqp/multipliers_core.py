"""The KKT certificate of a target from the target's own factorization (numba): explicit
multipliers, no null-space basis.

Level i is optimal at x under the levels above and the working set W when multipliers
``lambda`` of the rows above and ``mu`` of the bounds of W exist with

    G = A_i' (A_i x - b_i) + A_{<i}' lambda,   G_p = 0 off W,   mu_p = -s_p G_p >= 0 on W

(``s_p`` +1 at an upper side, -1 at a lower one; ``mu_p`` free where ``lb == ub``); the minimum
norm is the last level (``x`` in place of the gradient). `locoman.hqp.certificate` checks the
same conditions in the null space of the levels above, where ``lambda`` is gone and ``mu`` is a
nonnegative least squares. Here ``lambda`` comes from the target's factorization
(`bounded_core._target`): in the rotated basis of the free variables the levels' rows are block
lower triangular (level j's rows are ``R_j'`` on its ``rank_j`` columns, zero right of them),
so ``lambda`` is one back substitution per level above, from the lowest up, with the rows of a
rank-deficient level beyond its rank given 0. Then G is formed from A (not from the rotated
rows) and checked with `certificate`'s tolerance, ``STATIONARITY_TOL * (1 + max |g|)``, on
every variable: passing proves optimality whatever produced the multipliers. Failing proves
nothing (another ``lambda`` may pass where a level above is rank deficient, or where the
levels above already fix every variable): the caller then runs the null-space certificate.
"""

from __future__ import annotations

import numba
import numpy as np

from locoman.hqp.cascade_algebra import RANK_TOL
from locoman.hqp.certificate import EXACT_TOL, STATIONARITY_TOL
from locoman.hqp.linalg_core import apply_right, nnls, residuals, row_space_qr

_EXACT, _STAT, _RANK = EXACT_TOL, STATIONARITY_TOL, RANK_TOL  # compile-time constants


@numba.njit(cache=True)
def certified(A, b, starts, x, held, upper, lb, ub, factors):
    """True when multipliers from the target's ``factors`` (`bounded_core._target`: P, perm,
    at, ranks, Y) prove x (n,) the lexicographic optimum for the working set ``held`` (n,) at
    the sides ``upper``; False: not proven (see the module docstring)."""
    P, perm, at, ranks, Y = factors
    m, n = A.shape
    levels = starts.size - 1
    residual = residuals(A, b, x)
    lam = np.zeros(m)
    for i in range(levels + 1):
        top = starts[i] if i < levels else m  # the rows above level i
        g = x.copy() if i == levels else np.zeros(n)
        if i < levels:
            for q in range(starts[i], starts[i + 1]):
                for p in range(n):
                    g[p] += A[q, p] * residual[q]
        scale = np.abs(g).max()
        if scale <= _EXACT:
            continue
        off = at[i]
        rotated = np.zeros(off)  # the gradient in the rotated basis, columns before level i's
        if i == levels:
            rotated[:] = Y[:off]
        else:
            for q in range(starts[i], starts[i + 1]):
                for c in range(off):
                    rotated[c] += P[q, c] * residual[q]
        lam[:top] = 0.0
        _back_substitute(P, perm, starts, at, ranks, top, rotated, lam)
        tol = _STAT * (1.0 + scale)
        verdict = _stationary(A, g, lam, top, held, upper, lb, ub, tol)
        if verdict == 1:  # only bounds of W fail: other multipliers of the rows may pass
            factors_above = (P, perm, starts, at, ranks, top)
            lam = _other_multipliers(A, factors_above, g, lam, held, upper, lb, ub)
            verdict = _stationary(A, g, lam, top, held, upper, lb, ub, tol)
        if verdict:
            return False
    return True


@numba.njit(cache=True)
def _stationary(A, g, lam, top, held, upper, lb, ub, tol):
    """0 when ``G = g + A[:top]' lam`` (n,) meets the conditions of the module docstring within
    ``tol``; 1 when only a bound of the working set fails; 2 when a free variable does."""
    n = A.shape[1]
    G = g.copy()
    for q in range(top):
        if lam[q] != 0.0:
            for p in range(n):
                G[p] += A[q, p] * lam[q]
    verdict = 0
    for p in range(n):
        if not held[p]:
            if abs(G[p]) > tol:
                return 2
        elif lb[p] != ub[p] and (-G[p] if upper[p] else G[p]) < -tol:
            verdict = 1
    return verdict


@numba.njit(cache=True)
def _free_rows(starts, ranks, perm, top):
    """The rows above ``top`` whose multipliers the back substitution does not fix: a
    level's rows beyond its rank (all of them for a level of rank 0)."""
    out = []
    for j in range(starts.size - 1):
        s, e = starts[j], starts[j + 1]
        if s >= top:
            break
        for c in range(ranks[j], e - s):
            out.append(s + (c if ranks[j] == 0 else perm[s + c]))
    return np.array(out, dtype=np.int64)


@numba.njit(cache=True)
def _other_multipliers(A, factors_above, g, lam0, held, upper, lb, ub):
    """Multipliers ``lam0 + sum_k theta_k N_k`` (N_k: the back substitution's null vectors,
    one per row of `_free_rows`) whose bounds' multipliers are the nonnegative least squares
    of the working set's stationarity, ``min |G_W + M theta + S mu|`` over theta and mu >= 0
    (``S``: the sides' signs; both signs where ``lb == ub``); theta is eliminated through a
    pivoted QR of M. ``factors_above``: P, perm, starts, at, ranks and the rows' end ``top``."""
    P, perm, starts, at, ranks, top = factors_above
    m, n = A.shape
    rows = _free_rows(starts, ranks, perm, top)
    index = np.flatnonzero(held)
    k, w = rows.size, index.size
    if k == 0 or w == 0:
        return lam0
    N = np.zeros((k, m))
    Mt = np.empty((k, w))  # row c: the bounds' part of A' N_c
    nothing = np.zeros(at[starts.size - 1])
    for c in range(k):
        N[c, rows[c]] = 1.0
        _back_substitute(P, perm, starts, at, ranks, top, nothing, N[c])
        for a in range(w):
            t = 0.0
            for q in range(top):
                t += A[q, index[a]] * N[c, q]
            Mt[c, a] = t
    G = g.copy()  # the bounds' stationarity at lam0
    for q in range(top):
        for p in range(n):
            G[p] += A[q, p] * lam0[q]
    GW = np.empty(w)
    for a in range(w):
        GW[a] = G[index[a]]
    tau, order = np.empty(k), np.empty(k, dtype=np.int64)
    rank = row_space_qr(Mt, 0, k, 0, w, tau, order, _RANK)
    Q = np.eye(w)
    apply_right(Q, 0, w, Mt, 0, 0, w, tau, rank)  # M[:, order] = Q R
    rest = w - rank
    r = GW.copy()
    if rest:  # mu by NNLS on the complement of range(M)
        pinned = 0
        for a in range(w):
            pinned += lb[index[a]] == ub[index[a]]
        C = np.zeros((rest, w + pinned))
        f = np.zeros(rest)
        extra = w
        for a in range(w):
            sign = 1.0 if upper[index[a]] else -1.0
            both = lb[index[a]] == ub[index[a]]
            for d in range(rest):
                C[d, a] = sign * Q[a, rank + d]
                if both:
                    C[d, extra] = -C[d, a]
            extra += both
        for d in range(rest):
            for a in range(w):
                f[d] -= Q[a, rank + d] * GW[a]
        mu = nnls(C, f, 3 * (w + pinned) + 3)
        extra = w
        for a in range(w):
            sign = 1.0 if upper[index[a]] else -1.0
            r[a] += sign * mu[a]
            if lb[index[a]] == ub[index[a]]:
                r[a] -= sign * mu[extra]
                extra += 1
    y = np.zeros(rank)  # theta: M theta = -r, by R theta_order = -(Q' r)[:rank]
    for j in range(rank):
        for a in range(w):
            y[j] -= Q[a, j] * r[a]
    theta = np.zeros(rank)
    for j in range(rank - 1, -1, -1):
        t = y[j]
        for c in range(j + 1, rank):
            t -= Mt[c, j] * theta[c]
        theta[j] = t / Mt[j, j]
    lam = lam0.copy()
    for j in range(rank):
        for q in range(top):
            lam[q] += theta[j] * N[order[j], q]
    return lam


@numba.njit(cache=True)
def _back_substitute(P, perm, starts, at, ranks, top, rotated, lam):
    """The multipliers of the pivot rows above ``top`` in ``lam`` (the others as given) with
    ``P[:top]' lam = -rotated`` on the columns ``< rotated.size`` of the rotated basis: level
    j's ``R_j`` (``R_j[a, c] = P[starts[j] + c, at[j] + a]``, rows permuted by ``perm``), from
    the lowest level up."""
    levels = starts.size - 1
    for j in range(levels - 1, -1, -1):
        rank, s, e, o = ranks[j], starts[j], starts[j + 1], at[j]
        if rank == 0 or s >= top:
            continue
        rhs = np.empty(rank)
        for a in range(rank):
            t = rotated[o + a]
            for q in range(e, top):
                t += P[q, o + a] * lam[q]
            for c in range(rank, e - s):  # the level's own rows beyond its rank
                t += P[s + c, o + a] * lam[s + perm[s + c]]
            rhs[a] = -t
        zeta = np.zeros(rank)
        for a in range(rank - 1, -1, -1):
            t = rhs[a]
            for c in range(a + 1, rank):
                t -= P[s + c, o + a] * zeta[c]
            zeta[a] = t / P[s + a, o + a]
        for c in range(rank):
            lam[s + perm[s + c]] = zeta[c]
