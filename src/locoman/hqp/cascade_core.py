"""The cascade's compiled core (numba, ``cache=True``): its primal active set (`active_set`,
one call per bounded least-squares problem, every iteration inside it) and its runs of
equality levels met at once (`meet_run`, one call per run, the clamp rounds inside it).

`active_set`: ``min ||E dz - f||^2`` under ``lo <= cx + CZ dz <= up`` (``CZ = C Z``, ``cx =
C x`` at the start point), from a working set of constraints held at a side. Each iteration
takes the min-norm step to the least-squares optimum on the working set (a QR of the working
rows, pivoted when refactorized and updated by one reflector when a row joins, then a QR of
the cost in their null space), stops at the first constraint that
blocks it (which joins the set), or releases the constraint whose multiplier has the wrong
sign; `locoman.hqp.cascade_state._Cascade._active_set` documents its use. LAPACK's
Householder conventions (``dgeqp3``, ``dgeqrf``, ``dormqr``) are written out: at 20 to 100
columns the arithmetic is microseconds and LAPACK's calls from Python cost more than it.

A QR here is kept LAPACK's way in a (k, m) array ``B`` of the factored matrix ``M'``: R on and
above the diagonal, reflector j below it (``v[j] = 1`` implied) with ``tau[j]``. This module
imports numba (0.5 to 0.9 s): `locoman.hqp.cascade_algebra.cascade_core` imports it on first
use. The first
call compiles (22 s of CPU, once per machine: numba's cache beside this file; about 1 s to
load it in a new process).
"""

from __future__ import annotations

import numba
import numpy as np

FAIL, OPTIMAL = 0, 1  # status of `active_set`


@numba.njit(cache=True)
def _reflect(B: np.ndarray, j: int, t: float, v: np.ndarray) -> None:
    """``v <- H_j v`` in place: reflector j of the QR in B (k, m), ``H_j = I - t u u'`` with
    ``u = (0, ..., 0, 1, B[j+1:, j])``."""
    s = v[j]
    for p in range(j + 1, B.shape[0]):
        s += B[p, j] * v[p]
    s *= t
    v[j] -= s
    for p in range(j + 1, B.shape[0]):
        v[p] -= s * B[p, j]


@numba.njit(cache=True)
def _reflector(B: np.ndarray, j: int, below: float) -> float:
    """Reflector j from column j of B (k, m) in place, as LAPACK's ``dlarfg``: ``below`` is
    the squared norm of ``B[j+1:, j]``; R_jj on the diagonal, the reflector scaled below it.
    Returns tau (0 when nothing is below the diagonal: ``H_j = I``)."""
    if below <= 0.0:
        return 0.0
    alpha = B[j, j]
    norm = np.sqrt(alpha * alpha + below)
    beta = -norm if alpha >= 0.0 else norm
    scale = 1.0 / (alpha - beta)
    for p in range(j + 1, B.shape[0]):
        B[p, j] *= scale
    B[j, j] = beta
    return (beta - alpha) / beta


@numba.njit(cache=True)
def _householder_qr(
    B: np.ndarray, tau: np.ndarray, perm: np.ndarray, rank_tol: float, pivot: bool
) -> int:
    """Householder QR of B (k, m) in place (``B[:, perm] = Q R``, all ``min(k, m)`` steps),
    with ``pivot`` the largest remaining column first (else in order); returns the rank: the
    leading pivots ``|R_jj|`` above ``rank_tol * max(1, |R_00|)``."""
    k, m = B.shape
    for c in range(m):
        perm[c] = c
    steps = min(k, m)
    for j in range(steps):
        best, norm2 = j, -1.0
        for c in range(j, m if pivot else j + 1):
            s = 0.0
            for p in range(j, k):
                s += B[p, c] * B[p, c]
            if s > norm2:
                best, norm2 = c, s
        if best != j:
            for p in range(k):
                B[p, j], B[p, best] = B[p, best], B[p, j]
            perm[j], perm[best] = perm[best], perm[j]
        tau[j] = _reflector(B, j, norm2 - B[j, j] * B[j, j])
        if tau[j] == 0.0:
            continue
        for c in range(j + 1, m):
            _reflect(B, j, tau[j], B[:, c])
    tol = rank_tol * max(1.0, abs(B[0, 0])) if steps else 0.0
    for j in range(steps):
        if abs(B[j, j]) <= tol:
            return j
    return steps


@numba.njit(cache=True)
def _apply_q(B: np.ndarray, tau: np.ndarray, v: np.ndarray, transpose: bool) -> None:
    """``v <- Q v`` (or ``Q' v``) in place, Q (k, k) of the QR in B (k, m)."""
    k, m = B.shape
    steps = min(k, m)
    for i in range(steps):
        j = i if transpose else steps - 1 - i
        if tau[j] != 0.0:
            _reflect(B, j, tau[j], v)


@numba.njit(cache=True)
def _rotate(X: np.ndarray, B: np.ndarray, tau: np.ndarray) -> None:
    """``X <- X Q`` in place for X (q, k), Q of the QR in B (k, m)."""
    k, m = B.shape
    for j in range(min(k, m)):
        if tau[j] == 0.0:
            continue
        for r in range(X.shape[0]):
            _reflect(B, j, tau[j], X[r])


@numba.njit(cache=True)
def _solve_rt(B: np.ndarray, t: np.ndarray, m: int) -> np.ndarray:
    """y (m,) with ``R' y = t[:m]``, R the leading (m, m) upper triangle of B."""
    y = np.zeros(m)
    for i in range(m):
        s = t[i]
        for j in range(i):
            s -= B[j, i] * y[j]
        y[i] = s / B[i, i]
    return y


@numba.njit(cache=True)
def _coefficients(B: np.ndarray, perm: np.ndarray, rank: int, r: np.ndarray) -> np.ndarray:
    """y (rank,) with ``Q[:, :rank] y`` the min-norm least squares ``M dz = r`` (M' factored in
    B (k, m)): ``R[:rank]' y = r[perm]`` solved exactly when rank = m, else in least squares
    (a Householder QR of the (m, rank) full-column-rank ``R[:rank]'``)."""
    m = B.shape[1]
    rp = np.empty(m)
    for i in range(m):
        rp[i] = r[perm[i]]
    if rank == m:
        return _solve_rt(B, rp, m)
    L = np.zeros((m, rank))
    for i in range(m):
        for j in range(min(i + 1, rank)):
            L[i, j] = B[j, i]
    tau = np.zeros(rank)
    _householder_qr(L, tau, np.zeros(rank, dtype=np.int64), 0.0, False)
    _apply_q(L, tau, rp, True)
    y = np.zeros(rank)
    for i in range(rank - 1, -1, -1):  # R y = (Q' rp)[:rank]
        s = rp[i]
        for j in range(i + 1, rank):
            s -= L[i, j] * y[j]
        y[i] = s / L[i, i]
    return y


@numba.njit(cache=True)
def _factor(
    M: np.ndarray, rank_tol: float, pivot: bool = True
) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """The row space of M (m, k): QR of M' (pivoted or not) in a new (k, m) array, its tau,
    perm and rank."""
    m, k = M.shape
    B = np.ascontiguousarray(M.T)
    tau = np.zeros(min(k, m))
    perm = np.zeros(m, dtype=np.int64)
    rank = _householder_qr(B, tau, perm, rank_tol, pivot) if m and k else 0
    return B, tau, perm, rank


@numba.njit(cache=True)
def _append(
    B: np.ndarray,
    tau: np.ndarray,
    perm: np.ndarray,
    w: int,
    a: np.ndarray,
    EQ: np.ndarray,
    rank_tol: float,
) -> bool:
    """Append the row a (k,) to the working rows' QR (columns ``:w`` of B (k, k), LAPACK's
    form): ``Q' a``, one more reflector for its part below row w, and ``EQ <- EQ H_w``.
    False (nothing usable: refactorize) when there is no row left for it (w = k) or its pivot
    is at or below ``rank_tol * max(1, max |R_jj|)`` (a row dependent on the working ones)."""
    k = B.shape[0]
    if w >= k:
        return False
    B[:, w] = a
    for j in range(w):
        if tau[j] != 0.0:
            _reflect(B, j, tau[j], B[:, w])
    below = 0.0
    for r in range(w + 1, k):
        below += B[r, w] * B[r, w]
    tau[w] = _reflector(B, w, below)
    big = 1.0
    for j in range(w):
        big = max(big, abs(B[j, j]))
    if abs(B[w, w]) <= rank_tol * big:
        return False
    perm[w] = w
    if tau[w] != 0.0:
        for r in range(EQ.shape[0]):
            _reflect(B, w, tau[w], EQ[r])
    return True


@numba.njit(cache=True)
def active_set(
    E: np.ndarray,
    f: np.ndarray,
    CZ: np.ndarray,
    cx: np.ndarray,
    lo: np.ndarray,
    up: np.ndarray,
    dz: np.ndarray,
    start_work: np.ndarray,
    start_up: np.ndarray,
    max_iter: int,
    dual_tol: float,
    rank_tol: float,
    work_limit: float = np.inf,
) -> tuple[np.ndarray, int, int]:
    """Primal active set for ``min ||E dz - f||^2`` (E (q, k)) under ``lo <= cx + CZ d <= up``
    (CZ (p, k); ``cx`` (p,) at the start ``dz``), from the working set ``start_work`` (indices,
    each held at its upper side where ``start_up`` (p,) says so). Returns (dz (k,), status,
    iterations): `OPTIMAL`, or `FAIL` when the working set degenerates after the first
    iteration (dependent rows), after ``max_iter`` iterations, or when an iteration after
    the first would start beyond ``work_limit`` multiply-adds (counted ``k w^2 + q k w + p k``
    an iteration on w working rows: its factorizations and products)."""
    q, k = E.shape
    p = CZ.shape[0]
    dz = dz.copy()
    cx = cx.copy()
    upper = start_up.copy()
    work = np.empty(p + 1, dtype=np.int64)
    w = start_work.shape[0]
    work[:w] = start_work
    in_work = np.zeros(p, dtype=np.bool_)
    for i in range(w):
        in_work[work[i]] = True
    first = True
    spent = 0.0  # multiply-adds
    # the working rows' QR, kept between iterations: appended to when a constraint joins,
    # refactorized (``fresh``) after one leaves; EQ = E Q
    B_all = np.zeros((k, k))
    tau_all = np.zeros(k)
    perm_all = np.zeros(k, dtype=np.int64)
    EQ = np.empty((q, k))
    fresh = True
    for it in range(max_iter):
        refactor = fresh or not w
        spent += (k * w * w + q * k * w if refactor else k * w + q * k) + p * k
        if it and spent > work_limit:
            return dz, FAIL, it
        residual = f - E @ dz
        coef = np.zeros(k)
        if refactor:
            B, tau, perm, rank = _factor(CZ[work[:w]] if w else E, rank_tol)
            if w and rank < w:
                if not first:
                    return dz, FAIL, it + 1
                kept = work[:w][perm[:rank]].copy()
                for i in range(w):
                    in_work[work[i]] = False
                w = rank
                work[:w] = kept
                for i in range(w):
                    in_work[work[i]] = True
                B, tau, perm, rank = _factor(CZ[work[:w]] if w else E, rank_tol)
            if w:
                B_all[:, :w] = B
                tau_all[:w] = tau
                perm_all[:w] = perm
                EQ[:] = E
                _rotate(EQ, B, tau)
                fresh = False
        else:
            B, tau, perm, rank = B_all[:, :w], tau_all[:w], perm_all[:w], w
        first = False
        if w:
            sides = np.empty(w)
            for i in range(w):
                c = work[i]
                sides[i] = (up[c] if upper[c] else lo[c]) - cx[c]
            coef[:w] = _coefficients(B, perm, rank, sides)
            # a copy: `_factor` may factor a contiguous view in place, and EQ is kept
            inner_B, inner_tau, inner_perm, inner_rank = _factor(EQ[:, w:].copy(), rank_tol)
            tail = np.zeros(k - w)
            if inner_rank:
                rest = residual.copy()  # what the working rows' step leaves of the residual
                for r in range(q):
                    for j in range(w):
                        rest[r] -= EQ[r, j] * coef[j]
                tail[:inner_rank] = _coefficients(inner_B, inner_perm, inner_rank, rest)
                _apply_q(inner_B, inner_tau, tail, False)
            coef[w:] = tail
        elif rank:
            coef[:rank] = _coefficients(B, perm, rank, residual)
        step = coef
        if rank:
            _apply_q(B, tau, step, False)
        Cp = CZ @ step
        big = 1.0
        for i in range(k):
            big = max(big, abs(step[i]))
        block, ratio = -1, np.inf
        for c in range(p):
            if in_work[c] or abs(Cp[c]) <= 1e-13 * big:
                continue  # held, or parallel to the step
            a = (up[c] - cx[c]) / Cp[c]
            b = (lo[c] - cx[c]) / Cp[c]
            r = b if np.isnan(a) else (a if np.isnan(b) else max(a, b))
            if r < ratio:
                block, ratio = c, r
        alpha = max(0.0, ratio)
        if alpha >= 1.0:
            alpha, block = 1.0, -1
        dz += alpha * step
        cx += alpha * Cp
        if block >= 0:
            work[w] = block
            in_work[block] = True
            upper[block] = Cp[block] > 0.0
            fresh = (
                fresh or not w or not _append(B_all, tau_all, perm_all, w, CZ[block], EQ, rank_tol)
            )
            w += 1
            continue
        if not w:
            return dz, OPTIMAL, it + 1
        g = E.T @ (E @ dz - f)
        _apply_q(B, tau, g, True)
        mu_perm = np.empty(w)
        for i in range(w - 1, -1, -1):  # R mu_perm = -g[:w]
            s = -g[i]
            for j in range(i + 1, w):
                s -= B[i, j] * mu_perm[j]
            mu_perm[i] = s / B[i, i]
        mu = np.empty(w)
        big_mu = 1.0
        for i in range(w):
            mu[perm[i]] = mu_perm[i]
            big_mu = max(big_mu, abs(mu_perm[i]))
        worst, wrong = 0, -np.inf
        for i in range(w):
            c = work[i]
            # an upper side needs mu >= 0, a lower one mu <= 0; a pinned row (lo == up) is free
            v = 0.0 if lo[c] == up[c] else (-mu[i] if upper[c] else mu[i])
            if v > wrong:
                worst, wrong = i, v
        if wrong <= dual_tol * big_mu:
            return dz, OPTIMAL, it + 1
        in_work[work[worst]] = False
        for i in range(worst, w - 1):
            work[i] = work[i + 1]
        w -= 1
        fresh = True
    return dz, FAIL, max_iter


@numba.njit(cache=True)
def tolerance_bands(
    lo: np.ndarray, up: np.ndarray, feas_tol: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The tolerance bands (lo_tol, up_tol, lo_act, up_act) (p,) of the sides lo, up (p,) of
    `locoman.hqp.cascade_algebra._Hard`: ``lo - margin``, ``up + margin``, ``lo + margin``,
    ``up - margin`` with ``margin = feas_tol (1 + |side|)`` (NaN where an infinite side meets
    its infinite margin: never active)."""
    p = lo.shape[0]
    lo_tol, up_tol, lo_act, up_act = np.empty(p), np.empty(p), np.empty(p), np.empty(p)
    for i in range(p):
        lo_margin = feas_tol * (1.0 + abs(lo[i]))
        up_margin = feas_tol * (1.0 + abs(up[i]))
        lo_tol[i], lo_act[i] = lo[i] - lo_margin, lo[i] + lo_margin
        up_tol[i], up_act[i] = up[i] + up_margin, up[i] - up_margin
    return lo_tol, up_tol, lo_act, up_act


@numba.njit(cache=True)
def _met(C: np.ndarray, x: np.ndarray, lo_tol: np.ndarray, up_tol: np.ndarray) -> bool:
    """True when ``lo_tol <= C x <= up_tol`` (the hard constraints' tolerance bands)."""
    v = C @ x
    ok = True
    for i in range(v.shape[0]):
        ok &= lo_tol[i] <= v[i] <= up_tol[i]
    return ok


@numba.njit(cache=True)
def _exact_step(S: np.ndarray, t: np.ndarray, rank_tol: float) -> tuple[np.ndarray, bool]:
    """Min-norm dz (k,) with ``S dz = t`` for S (m, k), m <= k, by an unpivoted QR of S';
    False when S is not of full row rank (a pivot ``|R_jj|`` at or below ``rank_tol * max(1,
    max |R_jj|)``)."""
    m, k = S.shape
    B, tau, _, _ = _factor(S, rank_tol, False)
    small, big = np.inf, 1.0
    for j in range(m):
        small, big = min(small, abs(B[j, j])), max(big, abs(B[j, j]))
    y = np.zeros(k)
    if m and small <= rank_tol * big:
        return y, False
    y[:m] = _solve_rt(B, t, m)
    _apply_q(B, tau, y, False)
    return y, True


@numba.njit(cache=True)
def _clamp(
    M: np.ndarray,
    r: np.ndarray,
    x_new: np.ndarray,
    x: np.ndarray,
    Z: np.ndarray,
    C: np.ndarray,
    CZ: np.ndarray,
    sides: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray],
    rounds: int,
    rank_tol: float,
) -> tuple[np.ndarray, bool]:
    """A point meeting ``M dz = r`` (M (m, k)) and the hard constraints ``lo <= C x <= up``
    (``CZ = C Z``; ``sides``: lo, up and their tolerance bands lo_tol, up_tol), found from
    ``x + Z dz`` (Z of shape (0, 0): the identity) by holding the constraints that ``x_new``
    breaks at their side, then those the next try breaks; False when that fails within
    ``rounds`` rounds."""
    lo, up, lo_tol, up_tol = sides
    m, k = M.shape
    p = C.shape[0]
    cx = C @ x
    hold_lo = np.zeros(p, dtype=np.bool_)
    hold_up = np.zeros(p, dtype=np.bool_)
    for _ in range(rounds):
        v = C @ x_new
        broken = False
        for i in range(p):
            if v[i] < lo_tol[i]:
                hold_lo[i], broken = True, True
            elif v[i] > up_tol[i]:
                hold_up[i], broken = True, True
        if not broken:
            return x_new, True
        held = np.flatnonzero(hold_lo | hold_up)
        h = held.shape[0]
        if h + m > k:
            return x_new, False
        S = np.empty((h + m, k))
        t = np.empty(h + m)
        for i in range(h):
            c = held[i]
            S[i] = CZ[c]
            t[i] = (up[c] if hold_up[c] else lo[c]) - cx[c]
        S[h:] = M
        t[h:] = r
        dz, ok = _exact_step(S, t, rank_tol)
        if not ok:
            return x_new, False
        x_new = x + dz if Z.shape[0] == 0 else x + Z @ dz
    return x_new, _met(C, x_new, lo_tol, up_tol)


@numba.njit(cache=True)
def meet_run(
    M: np.ndarray,
    rhs: np.ndarray,
    ends: np.ndarray,
    x: np.ndarray,
    Z: np.ndarray,
    C: np.ndarray,
    CZ: np.ndarray,
    sides: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray],
    rounds: int,
    rank_tol: float,
) -> tuple[int, bool, np.ndarray, np.ndarray, np.ndarray]:
    """Meet exactly the longest prefix of a run of equality levels (rows ``M dz = rhs``, M
    (m, k) in the basis Z (n, k), or (0, 0) for the identity, at x; level i ends at row
    ``ends[i]``) whose rows are independent and whose min-norm step keeps the hard
    constraints ``lo <= C x <= up`` (``CZ = C Z``; `_clamp`ed if needed). One unpivoted QR
    of M' serves every prefix. Returns (levels met, clamped, x (n,), and the QR of M' in
    LAPACK's ``dgeqrf`` form: reflectors (k, m) and tau, whose first ``rows met`` rotate the
    basis); 0 levels when the longest independent prefix cannot be clamped, or none is
    independent."""
    k = M.shape[1]
    B, tau, _, _ = _factor(M, rank_tol, False)
    for cut in range(ends.shape[0], 0, -1):
        m = ends[cut - 1]
        small, big = np.inf, 1.0
        for j in range(m):
            small, big = min(small, abs(B[j, j])), max(big, abs(B[j, j]))
        if small <= rank_tol * big:
            continue  # dependent rows in this prefix
        y = np.zeros(k)
        y[:m] = _solve_rt(B, rhs, m)  # the prefix's leading (m, m) block
        _apply_q(B[:, :m], tau[:m], y, False)
        x_new = x + y if Z.shape[0] == 0 else x + Z @ y
        clamped = not _met(C, x_new, sides[2], sides[3])
        if clamped:
            x_new, ok = _clamp(M[:m], rhs[:m], x_new, x, Z, C, CZ, sides, rounds, rank_tol)
            if not ok:
                return 0, False, x, B, tau
        return cut, clamped, x_new, B, tau
    return 0, False, x, B, tau
