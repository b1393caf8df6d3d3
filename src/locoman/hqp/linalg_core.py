"""Compiled dense linear algebra for small problems (numba, ``cache=True``): Householder QR
with column pivoting stopped at the numerical rank, reflectors applied from the right,
triangular and full-column-rank least-squares solves, nonnegative least squares.

Every array is C-ordered float64 (row-major loops; the block reflector by BLAS products); a QR
is kept LAPACK's way: R on and above the diagonal, each reflector ``v`` below it (``v[j] = 1``
implied) with its ``tau``. This module imports numba: import it where a compiled path is first
needed, not at import of locoman (numba takes 0.5 to 0.9 s to import). The first call compiles
(or loads numba's on-disk cache, next to this file); later calls run the compiled code. Other
compiled kernels call these functions from their own ``numba.njit`` code.
"""

from __future__ import annotations

import numba
import numpy as np

EPS = 2.220446049250313e-16
FAST = {"reassoc", "contract", "nsz"}
"""numba's fastmath flags of these loops: sums reordered (SIMD), fused multiply-adds; no
assumption about inf or nan."""


@numba.njit(cache=True, fastmath=FAST)
def row_space_qr(
    M: np.ndarray,
    r0: int,
    count: int,
    c0: int,
    k: int,
    tau: np.ndarray,
    perm: np.ndarray,
    rank_tol: float,
) -> int:
    """Householder QR with column pivoting of ``B = M[r0:r0+count, c0:c0+k]'`` (k, count),
    stored transposed in M, in place: ``B[:, perm] = Q R``; stopped at the first pivot
    ``|R_jj|`` at or below ``rank_tol * max(1, |R_00|)``, returns that rank. Row ``r0 + c``
    of M then holds column c of R (``R[j, c] = M[r0 + c, c0 + j]``, j <= c) and, for
    c < rank, reflector c right of the diagonal (``v[c] = 1`` implied); ``tau`` (>= rank,)
    and ``perm`` (>= count,) receive the factors and the order."""
    for c in range(count):
        perm[c] = c
    tol = 0.0
    steps = min(k, count)
    for j in range(steps):
        best, norm2 = j, -1.0
        for c in range(j, count):  # the row of largest norm right of column j
            s = 0.0
            for p in range(c0 + j, c0 + k):
                s += M[r0 + c, p] * M[r0 + c, p]
            if s > norm2:
                best, norm2 = c, s
        norm = np.sqrt(norm2)
        if j == 0:
            tol = rank_tol * max(1.0, norm)
        if norm <= tol:
            return j
        rj = r0 + j
        if best != j:
            for p in range(c0, c0 + k):
                M[rj, p], M[r0 + best, p] = M[r0 + best, p], M[rj, p]
            perm[j], perm[best] = perm[best], perm[j]
        cj = c0 + j
        alpha = M[rj, cj]
        beta = -norm if alpha >= 0.0 else norm
        tau[j] = (beta - alpha) / beta
        scale = 1.0 / (alpha - beta)
        for p in range(cj + 1, c0 + k):
            M[rj, p] *= scale
        M[rj, cj] = beta
        for c in range(r0 + j + 1, r0 + count):  # H_j on the rows below
            s = M[c, cj]
            for p in range(cj + 1, c0 + k):
                s += M[rj, p] * M[c, p]
            s *= tau[j]
            M[c, cj] -= s
            for p in range(cj + 1, c0 + k):
                M[c, p] -= s * M[rj, p]
    return steps


@numba.njit(cache=True, fastmath=FAST)
def apply_right(
    Z: np.ndarray,
    z0: int,
    z1: int,
    V: np.ndarray,
    v0: int,
    c0: int,
    k: int,
    tau: np.ndarray,
    count: int,
):
    """``Z[z0:z1, c0:c0+k] <- Z[z0:z1, c0:c0+k] H_0 ... H_{count-1}`` in place, reflector j
    of `row_space_qr` in row ``v0 + j`` of V (columns ``c0 + j + 1 : c0 + k``), as one
    block reflector ``I - V T V'`` applied by three BLAS products (2.4 times the row loop's
    speed on the controller's first level, 30 rows by 38 columns and 15 reflectors)."""
    if count == 0 or z1 <= z0:
        return
    Vt = np.zeros((count, k))  # the reflectors as rows, and T: H_0 ... H_{r-1} = I - V T V'
    for j in range(count):
        Vt[j, j] = 1.0
        for c in range(j + 1, k):
            Vt[j, c] = V[v0 + j, c0 + c]
    T = np.zeros((count, count))
    for j in range(count):
        T[j, j] = tau[j]
        for a in range(j):
            s = 0.0
            for c in range(j, k):
                s += Vt[a, c] * Vt[j, c]
            T[a, j] = s
        for a in range(j):  # T[:j, j] = -tau_j T[:j, :j] (V[:, :j]' v_j)
            s = 0.0
            for c in range(a, j):
                s += T[a, c] * T[c, j] if c != a else T[a, a] * T[a, j]
            T[a, j] = s
        for a in range(j):
            T[a, j] *= -tau[j]
    block = np.ascontiguousarray(Z[z0:z1, c0 : c0 + k])  # three BLAS products
    block -= ((block @ Vt.T) @ T) @ Vt
    Z[z0:z1, c0 : c0 + k] = block


@numba.njit(cache=True, fastmath=FAST)
def apply_q(v: np.ndarray, V: np.ndarray, v0: int, c0: int, k: int, tau: np.ndarray, count: int):
    """``v[c0:c0+k] <- Q v[c0:c0+k]`` in place, ``Q = H_0 ... H_{count-1}`` of `apply_right`'s
    reflectors."""
    for j in range(count - 1, -1, -1):
        cj = c0 + j
        s = v[cj]
        for c in range(cj + 1, c0 + k):
            s += V[v0 + j, c] * v[c]
        s *= tau[j]
        v[cj] -= s
        for c in range(cj + 1, c0 + k):
            v[c] -= s * V[v0 + j, c]


@numba.njit(cache=True, fastmath=FAST)
def solve_r_transposed(M: np.ndarray, r0: int, c0: int, rhs: np.ndarray, count: int) -> np.ndarray:
    """y (count,) with ``R[:count, :count]' y = rhs[:count]``, R of `row_space_qr` (stored
    transposed: ``R[j, i] = M[r0 + i, c0 + j]``)."""
    y = np.empty(count)
    for i in range(count):
        s = rhs[i]
        for j in range(i):
            s -= M[r0 + i, c0 + j] * y[j]
        y[i] = s / M[r0 + i, c0 + i]
    return y


@numba.njit(cache=True, fastmath=FAST)
def lstsq_full_column(L: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """y (q,) minimizing ``||L y - rhs||`` for L (p, q), p >= q, of full column rank
    (Householder QR of a copy)."""
    p, q = L.shape
    W = L.copy()
    r = rhs.copy()
    for j in range(q):
        norm = 0.0
        for i in range(j, p):
            norm += W[i, j] * W[i, j]
        norm = np.sqrt(norm)
        if norm == 0.0:
            continue
        alpha = W[j, j]
        beta = -norm if alpha >= 0.0 else norm
        t = (beta - alpha) / beta
        scale = 1.0 / (alpha - beta)
        for i in range(j + 1, p):
            W[i, j] *= scale
        W[j, j] = beta
        for c in range(j + 1, q):
            s = W[j, c]
            for i in range(j + 1, p):
                s += W[i, j] * W[i, c]
            s *= t
            W[j, c] -= s
            for i in range(j + 1, p):
                W[i, c] -= s * W[i, j]
        s = r[j]
        for i in range(j + 1, p):
            s += W[i, j] * r[i]
        s *= t
        r[j] -= s
        for i in range(j + 1, p):
            r[i] -= s * W[i, j]
    y = np.zeros(q)
    for i in range(q - 1, -1, -1):
        if W[i, i] == 0.0:
            continue
        s = r[i]
        for j in range(i + 1, q):
            s -= W[i, j] * y[j]
        y[i] = s / W[i, i]
    return y


@numba.njit(cache=True, fastmath=FAST)
def nnls(C: np.ndarray, f: np.ndarray, max_iter: int) -> np.ndarray:
    """mu (w,) >= 0 minimizing ``||C mu - f||`` for C (d, w): Lawson and Hanson's active set
    (a column joins the passive set when its gradient exceeds ``10 eps max(d, w) max|C|
    max(1, |f|)``; at most ``max_iter`` joins)."""
    d, w = C.shape
    mu = np.zeros(w)
    passive = np.zeros(w, dtype=np.bool_)
    big = 0.0
    for i in range(d):
        for j in range(w):
            big = max(big, abs(C[i, j]))
    fmax = 1.0
    for i in range(d):
        fmax = max(fmax, abs(f[i]))
    tol = 10.0 * EPS * max(d, w) * max(big, 1.0) * fmax
    residual = f.copy()
    for _ in range(max_iter):
        best, grad = -1, tol
        for j in range(w):  # the most promising column outside the passive set
            if passive[j]:
                continue
            s = 0.0
            for i in range(d):
                s += C[i, j] * residual[i]
            if s > grad:
                best, grad = j, s
        if best < 0:
            break
        passive[best] = True
        for _inner in range(3 * w + 3):
            idx = np.flatnonzero(passive)
            sub = np.empty((d, idx.size))
            for i in range(d):
                for c in range(idx.size):
                    sub[i, c] = C[i, idx[c]]
            s_p = lstsq_full_column(sub, f) if idx.size <= d else np.zeros(idx.size)
            alpha, feasible = 1.0, True
            for c in range(idx.size):
                if s_p[c] <= 0.0:
                    feasible = False
                    step = mu[idx[c]] / (mu[idx[c]] - s_p[c]) if mu[idx[c]] > s_p[c] else 0.0
                    alpha = min(alpha, step)
            if feasible:
                for c in range(idx.size):
                    mu[idx[c]] = s_p[c]
                break
            for c in range(idx.size):
                j = idx[c]
                mu[j] += alpha * (s_p[c] - mu[j])
                if mu[j] <= tol:
                    mu[j], passive[j] = 0.0, False
        for i in range(d):
            s = f[i]
            for j in range(w):
                s -= C[i, j] * mu[j]
            residual[i] = s
    return mu


@numba.njit(cache=True)
def residuals(A: np.ndarray, b: np.ndarray, x: np.ndarray) -> np.ndarray:
    """``A x - b`` (m,), row by row."""
    m, n = A.shape
    out = np.empty(m)
    for q in range(m):
        t = -b[q]
        for p in range(n):
            t += A[q, p] * x[p]
        out[q] = t
    return out


@numba.njit(cache=True)
def equal_row_norms(A: np.ndarray, b: np.ndarray, r0: int, r1: int):
    """Rotate rows ``r0:r1`` of A (and b) in place by an orthogonal transformation that gives
    them one norm (their root mean square): the least squares ``||A x - b||`` of those rows is
    unchanged. Plane rotations of the longest and the shortest row, each setting the shorter
    one to the mean squared norm (reachable: the rotated pair's squared norms range between
    the eigenvalues of its Gram matrix, which enclose the mean)."""
    count, n = r1 - r0, A.shape[1]
    if count < 2:
        return
    d = np.empty(count)
    for q in range(count):
        s = 0.0
        for p in range(n):
            s += A[r0 + q, p] * A[r0 + q, p]
        d[q] = s
    mean = d.mean()
    for _ in range(count - 1):
        i, j = int(np.argmax(d)), int(np.argmin(d))
        high, low = d[i] - mean, d[j] - mean
        if high <= 1e-14 * mean or low >= 0.0:
            break
        c = 0.0
        for p in range(n):
            c += A[r0 + i, p] * A[r0 + j, p]
        # row j <- cos row j + sin row i has squared norm mean: t = tan, high t^2 + 2 c t + low = 0
        root = np.sqrt(c * c - high * low)
        t = -low / (c + root) if c >= 0.0 else -low / (c - root)  # the root of least |t|
        cs = 1.0 / np.sqrt(1.0 + t * t)
        sn = t * cs
        for p in range(n):
            ai, aj = A[r0 + i, p], A[r0 + j, p]
            A[r0 + j, p] = cs * aj + sn * ai
            A[r0 + i, p] = cs * ai - sn * aj
        bi, bj = b[r0 + i], b[r0 + j]
        b[r0 + j], b[r0 + i] = cs * bj + sn * bi, cs * bi - sn * bj
        s = 0.0
        for p in range(n):
            s += A[r0 + i, p] * A[r0 + i, p]
        d[i], d[j] = s, mean


@numba.njit(cache=True)
def equal_level_norms(A: np.ndarray, b: np.ndarray, starts: np.ndarray):
    """`equal_row_norms` of each level in place, level i the rows ``starts[i]:starts[i+1]``
    (one call for the stack)."""
    for i in range(starts.size - 1):
        equal_row_norms(A, b, starts[i], starts[i + 1])
