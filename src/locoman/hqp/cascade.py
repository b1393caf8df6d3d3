"""Kanoun's cascade: one level at a time in the null space of what the levels above fixed.

State, for n variables: a point ``x`` (n,) that meets everything fixed so far, and an
orthonormal basis ``Z`` (n, k) of the directions still free; a level moves ``x`` by ``Z dz``
(dz (k,)). The hard constraints of every step are the bounds ``lb <= x <= ub`` and the
inequality rows kept from the levels above, stacked as ``lo <= C x <= up``.

Per level (rows ``lower <= A x <= upper``, ``M = A Z`` (m, k)):

* consecutive equality levels whose rows are independent in the freedom left are met exactly
  at once: the min-norm solution of the stacked rows (one QR), which is what the level-by-level
  cascade gives. If it breaks hard constraints, they are clamped (held at the side they break,
  solved again). Each level is then met exactly, so it is optimal.
* otherwise, an equality level is ``min ||M dz - (b - A x)||`` under the hard constraints: the
  min-norm least-squares step (QR with column pivoting) if it keeps them; else one step of a
  primal active-set method on the constraints active at x (those the levels above ended on),
  else a DAQP QP that proposes the working set, polished by the active-set method to the exact
  optimum. A level that takes all the freedom left (a posture task) is one strictly convex QP.
  Then ``Z <- Z null(M)``: every optimum of the level has the same ``A x`` (the cost is
  strictly convex in ``A x``), so fixing ``A x`` is exact.
* an inequality level: nothing moves when x meets its rows; otherwise one DAQP dense QP
  ``min ||s||^2 + ||M_eq dz - r_eq||^2`` s.t. ``lower - A x <= M dz + s <= upper - A x``
  (slack ``s`` on its inequality rows, its equality rows in the cost) under the hard
  constraints. Its rows left violated, and its equality rows, are then fixed at their achieved
  value (they are on the same side at every optimum: Kanoun, Escande); its other rows become
  hard constraints, widened to their achieved value.
* last, the minimum-norm point ``min ||x + Z dz||`` of what is left (closed form, or a strictly
  convex QP when a hard constraint binds), so that the answer is unique.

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
* DAQP: ``primal_tol`` 1e-8. Semi-definite QPs (free directions carry no cost) use DAQP's
  proximal iterations, which are exact (``eps_prox`` 1e-2, stationarity ``eta_prox`` 1e-10);
  a QP regularized by ``POLISH_REG`` 1e-8 (relative) only proposes a working set. A QP reported
  infeasible is solved once more with the hard constraints loosened by ``FEAS_TOL`` (round-off
  in what the levels above fixed).
"""

from __future__ import annotations

import time

import daqp
import numpy as np
from numpy.typing import NDArray
from scipy.linalg import lapack

from locoman.errors import HqpError
from locoman.hqp.level import FloatArray, Level
from locoman.hqp.solution import HqpSolution, LevelInfo, Status
from locoman.hqp.validate import Problem

BoolArray = NDArray[np.bool_]
IntArray = NDArray[np.intp]

RANK_TOL = 1e-10
FEAS_TOL = 1e-9
DUAL_TOL = 1e-9
VIOLATED_TOL = 1e-6
POLISH_REG = 1e-8
NORMAL_EQ_RATIO = 1e-3
CLAMP_ROUNDS = 4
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
    value is met above ``lo_tol``, and (``activity``) active at its lower side below
    ``lo + margin``."""

    __slots__ = ("C", "lo", "lo_tol", "up", "up_tol")

    def __init__(self, C: FloatArray, lo: FloatArray, up: FloatArray):
        self.C, self.lo, self.up = C, lo, up
        self.lo_tol, self.up_tol = lo - _margin(lo), up + _margin(up)

    def met(self, x: FloatArray) -> bool:
        """True when x (n,) meets every constraint within its tolerance band."""
        v = self.C @ x
        return bool(np.maximum(self.lo_tol - v, v - self.up_tol).max() <= 0.0)

    def activity(self, cx: FloatArray) -> tuple[BoolArray, BoolArray]:
        """Masks (p,) of the constraints active at their lower / upper side at ``C x = cx``."""
        lo, up = self.lo, self.up
        with np.errstate(invalid="ignore"):  # -inf + inf on free sides: nan, never active
            return lo + _margin(lo) >= cx, up - _margin(up) <= cx


class _Cascade:
    """The cascade's state between levels (see the module docstring)."""

    def __init__(self, problem: Problem, x0: FloatArray | None):
        n = problem.n
        self.n = n
        self.x: FloatArray = np.minimum(np.maximum(0.0, problem.lb), problem.ub)
        self.Z: FloatArray | None = None  # None: the identity (nothing fixed yet)
        self.x0 = x0
        self.blocks: list[tuple[FloatArray, FloatArray, FloatArray]] = []
        b = problem.bounded
        if b.shape[0] == n:
            self.blocks.append((np.eye(n), problem.lb, problem.ub))
        elif b.shape[0]:
            self.blocks.append((np.eye(n)[b], problem.lb[b], problem.ub[b]))
        self._hard: _Hard | None = None
        self.iterations = 0
        self.qp_active: IntArray = np.zeros(0, dtype=int)  # hard constraints active in the last QP

    @property
    def k(self) -> int:
        """Number of free directions left."""
        return self.n if self.Z is None else int(self.Z.shape[1])

    def _basis(self) -> FloatArray:
        """Z (n, k) in Fortran order (the identity before anything is fixed)."""
        return np.eye(self.n, order="F") if self.Z is None else self.Z

    def _move(self, dz: FloatArray) -> FloatArray:
        """The point ``x + Z dz`` (n,)."""
        return self.x + (dz if self.Z is None else self.Z @ dz)

    # -- hard constraints -------------------------------------------------------------------
    def hard(self) -> _Hard | None:
        """All hard constraints (bounds first, then the kept rows), or None if there is none."""
        if self._hard is None and self.blocks:
            if len(self.blocks) == 1:
                self._hard = _Hard(*self.blocks[0])
            else:
                self._hard = _Hard(
                    np.vstack([blk[0] for blk in self.blocks]),
                    np.concatenate([blk[1] for blk in self.blocks]),
                    np.concatenate([blk[2] for blk in self.blocks]),
                )
        return self._hard

    def _keep(self, A: FloatArray, lo: FloatArray, up: FloatArray) -> None:
        self.blocks.append((A, lo, up))
        self._hard = None

    def _broken(self, x: FloatArray) -> _Hard | None:
        """The hard constraints if x (n,) breaks one of them, else None."""
        hard = self.hard()
        return None if hard is None or hard.met(x) else hard

    # -- constrained least squares ----------------------------------------------------------
    def _least_squares(
        self, E: FloatArray, f: FloatArray, hard: _Hard, where: str, *, full_rank: bool
    ) -> FloatArray:
        """``min ||E dz - f||^2`` (E (q, k), f (q,)) under the hard constraints; returns dz (k,).

        E of full column rank: one strictly convex QP (DAQP). Otherwise one step of the
        active-set method on the constraints active at x (the optimum when the working set of
        the levels above still holds); else a DAQP QP regularized by ``POLISH_REG`` proposes a
        working set that the active-set method polishes to the exact optimum; DAQP's proximal
        mode, exact but slow, if that fails too."""
        H, g = E.T @ E, -(E.T @ f)
        if full_rank:
            return self._qp(H, g, None, where, convex=True)
        dz = self._active_set(E, f, hard, None, max_iter=1)
        if dz is not None:
            return dz
        reg = POLISH_REG * max(1.0, float(H.diagonal().max()))
        start = self._qp(H + reg * np.eye(self.k), g, None, where, convex=True)
        dz = self._active_set(
            E, f, hard, start, max_iter=2 * hard.C.shape[0] + 10, active=self.qp_active
        )
        if dz is not None:
            return dz
        return self._qp(H, g, None, where, convex=False)

    def _active_set(
        self,
        E: FloatArray,
        f: FloatArray,
        hard: _Hard,
        start: FloatArray | None,
        *,
        max_iter: int,
        active: IntArray | None = None,
    ) -> FloatArray | None:
        """Primal active-set method for ``min ||E dz - f||^2`` under ``lo <= C (x + Z dz) <= up``.

        Starts at ``start`` (dz = 0 if None; feasible within the tolerances) with the
        constraints active there as working set, or with ``active`` (indices of hard
        constraints, e.g. those with a multiplier in the QP that gave ``start``), each at the
        side it is nearer. Each iteration takes the min-norm step to the
        least-squares optimum on the working set, stops at the first constraint that blocks it
        (which joins the set), or releases the constraint whose multiplier has the wrong sign.
        Returns None when the working set degenerates (dependent constraints) or after
        ``max_iter`` iterations.
        """
        C, lo, up = hard.C, hard.lo, hard.up
        Z = self._basis()
        k = Z.shape[1]
        dz = np.zeros(k) if start is None else start
        cx = C @ self._move(dz)  # C (x + Z dz), kept up to date
        if active is None:
            at_lo, at_up = hard.activity(cx)
            work = np.flatnonzero(at_lo | at_up).tolist()
        else:
            with np.errstate(invalid="ignore"):  # inf - inf on free sides
                at_up = np.abs(up - cx) < np.abs(cx - lo)
            work = active.tolist()
        upper = {i: bool(at_up[i]) for i in work}  # side of each working constraint
        pinned = {i: bool(lo[i] == up[i]) for i in work}
        first = True
        for _ in range(max_iter):
            self.iterations += 1
            residual = f - E @ dz
            w = len(work)
            if w:
                space = _RowSpace(C[work] @ Z)
                if space.rank < w:
                    if not first:
                        return None
                    work = [work[j] for j in space.perm[: space.rank].tolist()]
                    w = len(work)
                    space = _RowSpace(C[work] @ Z)
            first = False
            coef = np.zeros(k)
            if w:
                sides = np.array([up[i] if upper[i] else lo[i] for i in work])
                coef[:w] = space.coefficients(sides - cx[work])
                EQ = space.rotate(np.asfortranarray(E))
                inner = _RowSpace(EQ[:, w:])
                tail = np.zeros(k - w)
                if inner.rank:
                    tail[: inner.rank] = inner.coefficients(residual - EQ[:, :w] @ coef[:w])
                coef[w:] = inner.apply(tail)
                step = space.apply(coef)
            else:
                space = _RowSpace(E)
                if space.rank:
                    coef[: space.rank] = space.coefficients(residual)
                step = space.apply(coef)
            Cp = C @ (step if self.Z is None else Z @ step)
            with np.errstate(divide="ignore", invalid="ignore"):
                # the step length at which each constraint meets the side it moves toward
                ratios = np.fmax((up - cx) / Cp, (lo - cx) / Cp)
            ratios[work] = np.inf
            ratios[np.abs(Cp) <= 1e-13 * max(1.0, float(np.abs(step).max()))] = np.inf  # parallel
            block = int(np.argmin(ratios))
            alpha = max(0.0, float(ratios[block]))
            if alpha >= 1.0:
                alpha, block = 1.0, -1
            block_up = block >= 0 and Cp[block] > 0.0
            dz = dz + alpha * step
            cx = cx + alpha * Cp
            if block >= 0:
                work.append(block)
                upper[block] = block_up
                pinned[block] = bool(lo[block] == up[block])
                continue
            if not w:
                return dz
            gradient = E.T @ (E @ dz - f)
            mu_perm = _dtrtrs(space.qr, -space.apply(gradient, transpose=True)[:w])[0]
            mu = np.empty(w)
            mu[space.perm] = mu_perm
            # an upper side needs mu >= 0, a lower one mu <= 0; a pinned row (lo == up) is free
            wrong = [
                0.0 if pinned[i] else (-v if upper[i] else v)
                for i, v in zip(work, mu.tolist(), strict=True)
            ]
            worst = max(range(w), key=wrong.__getitem__)
            if wrong[worst] <= DUAL_TOL * max(1.0, float(np.abs(mu).max())):
                return dz
            del work[worst]
        return None

    # -- the dense QP (DAQP) ----------------------------------------------------------------
    def _qp(
        self,
        Hz: FloatArray,
        fz: FloatArray,
        slack: tuple[FloatArray, FloatArray, FloatArray] | None,
        where: str,
        *,
        convex: bool = False,
    ) -> FloatArray:
        """``min 1/2 dz'Hz dz + fz'dz + 1/2 ||s||^2`` s.t. ``lo <= Ms dz + s <= up`` (slack rows)
        and the hard constraints; returns dz (k,).

        ``convex``: Hz is positive definite, tried first without proximal iterations. When DAQP
        fails, the QP is tried again in proximal mode (an ill-conditioned Hz), then with the
        hard constraints loosened by ``FEAS_TOL`` (round-off in what the levels above fixed)."""
        attempts = [(DAQP_PROX, False), (DAQP_PROX, True)]
        if convex:
            attempts.insert(0, (DAQP_CONVEX, False))
        for options, loosen in attempts[:-1]:
            try:
                return self._qp_once(Hz, fz, slack, where, options, loosen=loosen)
            except HqpError:
                pass
        return self._qp_once(Hz, fz, slack, where, attempts[-1][0], loosen=True)

    def _qp_once(
        self,
        Hz: FloatArray,
        fz: FloatArray,
        slack: tuple[FloatArray, FloatArray, FloatArray] | None,
        where: str,
        options: dict[str, float],
        *,
        loosen: bool,
    ) -> FloatArray:
        k = self.k
        ms = 0 if slack is None else slack[0].shape[0]
        nv = k + ms
        H = np.zeros((nv, nv))
        H[:k, :k] = Hz
        H[np.arange(k, nv), np.arange(k, nv)] = 1.0
        f = np.zeros(nv)
        f[:k] = fz
        rows: list[FloatArray] = []
        los: list[FloatArray] = []
        ups: list[FloatArray] = []
        hard = self.hard()
        if hard is not None:
            cx = hard.C @ self.x
            rows.append(np.hstack([hard.C @ self._basis(), np.zeros((hard.C.shape[0], ms))]))
            los.append((hard.lo_tol if loosen else hard.lo) - cx)
            ups.append((hard.up_tol if loosen else hard.up) - cx)
        if slack is not None:
            rows.append(np.hstack([slack[0], np.eye(ms)]))
            los.append(slack[1])
            ups.append(slack[2])
        A = np.vstack(rows) if rows else np.zeros((0, nv))
        bl = np.maximum(np.concatenate(los), -DAQP_INF) if los else np.zeros(0)
        bu = np.minimum(np.concatenate(ups), DAQP_INF) if ups else np.zeros(0)
        start = np.zeros(nv)  # x itself: DAQP starts from the constraints active there
        if self.x0 is not None:
            shift = self.x0 - self.x
            start[:k] = shift if self.Z is None else self.Z.T @ shift
        if slack is not None:
            v = slack[0] @ start[:k]
            start[k:] = np.minimum(np.maximum(v, slack[1]), slack[2]) - v
        sense = np.zeros(bu.shape[0], dtype=np.intc)
        y, _, flag, info = daqp.solve(H, f, A, bu, bl, sense, primal_start=start, **options)
        if flag < 1:
            raise HqpError(
                f"cascade: DAQP failed on {where}: exit flag {flag} "
                f"({DAQP_EXIT.get(flag, 'unknown')})",
                backend="cascade",
                problem={"H": H, "f": f, "A": A, "bupper": bu, "blower": bl},
            )
        self.iterations += int(info["iterations"])
        p = 0 if hard is None else hard.C.shape[0]
        self.qp_active = np.flatnonzero(np.asarray(info["lam"])[:p] != 0.0)
        return np.asarray(y[:k])

    # -- levels -----------------------------------------------------------------------------
    def equality_block(self, levels: list[Level]) -> bool | None:
        """Meet consecutive equality levels exactly, at once, when their rows (m in all) are
        independent in the freedom left (m <= k). The step is the min-norm solution of the
        stacked rows (what the level-by-level cascade gives); when it breaks hard constraints,
        these are clamped (held at the side they break, then solved again, for at most
        ``CLAMP_ROUNDS`` rounds). Every level is then met exactly, hence optimal. Returns
        whether constraints were clamped, or None (nothing changed) when the block fails.
        """
        A = np.concatenate([lv.A for lv in levels]) if len(levels) > 1 else levels[0].A
        Z = self.Z
        M = A if Z is None else A @ Z
        m, k = M.shape
        if m > k:
            return None
        r = np.concatenate([lv.lower for lv in levels]) - A @ self.x
        exact = _exact_step(M, r)
        if exact is None:
            return None
        dz, qr, tau = exact
        x_exact = self._move(dz)
        hard = self._broken(x_exact)
        x_new = x_exact if hard is None else self._clamp(M, r, x_exact, hard)
        if x_new is None:
            return None
        self.x = x_new
        if Z is None:  # the null space: Q's last k - m columns
            self.Z = _dormqr("L", "N", qr, tau, np.eye(k, k - m, -m, order="F"), 64 * k + 64)[0]
        else:
            self.Z = _dormqr("R", "N", qr, tau, Z, 64 * self.n + 64)[0][:, m:]
        return hard is not None

    def _clamp(
        self, M: FloatArray, r: FloatArray, x_new: FloatArray, hard: _Hard
    ) -> FloatArray | None:
        """A point meeting ``M dz = r`` (M (m, k)) and the hard constraints, found by holding
        the constraints that ``x_new`` breaks at their side, then those the next try breaks;
        None when that fails within ``CLAMP_ROUNDS`` rounds."""
        C, Z = hard.C, self.Z
        cx = C @ self.x
        hold_lo = np.zeros(C.shape[0], dtype=bool)
        hold_up = np.zeros(C.shape[0], dtype=bool)
        for _ in range(CLAMP_ROUNDS):
            v = C @ x_new
            below, above = v < hard.lo_tol, v > hard.up_tol
            if not (below.any() or above.any()):
                return x_new
            hold_lo |= below
            hold_up |= above
            held = hold_lo | hold_up
            CW = C[held]
            S = np.concatenate([CW if Z is None else CW @ Z, M])
            if S.shape[0] > S.shape[1]:
                return None
            side = np.where(hold_up[held], hard.up[held], hard.lo[held])
            exact = _exact_step(S, np.concatenate([side - cx[held], r]))
            if exact is None:
                return None
            x_new = self._move(exact[0])
        return x_new if hard.met(x_new) else None

    def equality(self, level: Level, where: str) -> tuple[int, bool]:
        """Optimize an equality level; returns (rank fixed, needed more than least squares)."""
        A, Z = level.A, self.Z
        M = A if Z is None else A @ Z
        r = level.lower - A @ self.x
        m, k = M.shape
        if m >= k:  # e.g. a posture task, which takes all the freedom left
            dz = _tall_solve(M, r)
            if dz is not None:
                x_ls = self._move(dz)
                hard = self._broken(x_ls)
                if hard is not None:
                    x_ls = self._move(self._least_squares(M, r, hard, where, full_rank=True))
                self.x = x_ls
                self.Z = np.zeros((self.n, 0), order="F")
                return k, hard is not None
        space = _RowSpace(M)
        if space.rank == 0:
            return 0, False
        ZQ = space.rotate(self._basis())
        x_ls = self.x + ZQ[:, : space.rank] @ space.coefficients(r)
        hard = self._broken(x_ls)
        if hard is not None:
            dz = self._least_squares(M, r, hard, where, full_rank=space.rank == k)
            x_ls = self._move(dz)
        self.x = x_ls
        self.Z = ZQ[:, space.rank :]
        return space.rank, hard is not None

    def inequality(self, level: Level, where: str) -> tuple[int, bool]:
        """Optimize an inequality level; returns (rank fixed, needed a QP)."""
        A, lo, up = level.A, level.lower, level.upper
        ax = A @ self.x
        gap = ax - ax.clip(lo, up)  # violation of each row
        needs_qp = float(np.abs(gap).max()) > FEAS_TOL * (1.0 + float(np.abs(ax).max()))
        M = A if self.Z is None else A @ self.Z
        equal = level.pinned
        if needs_qp:
            Me = M[equal]
            ineq = ~equal
            slack = (M[ineq], lo[ineq] - ax[ineq], up[ineq] - ax[ineq]) if ineq.any() else None
            self.x = self._move(
                self._qp(Me.T @ Me, -(Me.T @ (lo[equal] - ax[equal])), slack, where)
            )
            ax = A @ self.x
            violated = np.maximum(lo - ax, ax - up) > VIOLATED_TOL
            held = equal | violated
        else:
            held = equal
        if not held.any():
            self._keep(A, np.minimum(lo, ax), np.maximum(up, ax))
            return 0, needs_qp
        kept = ~held
        if kept.any():
            self._keep(A[kept], np.minimum(lo[kept], ax[kept]), np.maximum(up[kept], ax[kept]))
        space = _RowSpace(M[held])
        self.Z = space.rotate(self._basis())[:, space.rank :]
        return space.rank, needs_qp

    def minimum_norm(self) -> None:
        """Move to the minimum-norm point of what is left: ``min ||x + Z dz||``."""
        if self.k == 0:
            return
        Z = self.Z
        target = -self.x if Z is None else -(Z.T @ self.x)
        x_mn = self._move(target)
        hard = self._broken(x_mn)
        if hard is not None:
            identity = np.eye(self.k)
            x_mn = self._move(
                self._least_squares(identity, target, hard, "the minimum norm", full_rank=True)
            )
        self.x = x_mn


def _met_block(state: _Cascade, levels: tuple[Level, ...], i: int) -> tuple[int, bool]:
    """Meet exactly the longest run of equality levels from ``i`` that `equality_block` can
    (the run stops at an inequality level and at the freedom left; a failing run is retried
    without its last level). Returns the index after the run (``i`` when even level i alone
    fails: it goes through the level-by-level path) and whether constraints were clamped."""
    members: list[int] = []
    rows, j = 0, i
    while j < len(levels) and levels[j].kind != "inequality":
        if levels[j].kind == "equality":
            if rows + levels[j].n_rows > state.k:
                break
            members.append(j)
            rows += levels[j].n_rows
        j += 1
    for cut in range(len(members), 0, -1):
        clamped = state.equality_block([levels[m] for m in members[:cut]])
        if clamped is not None:
            return members[cut - 1] + 1, clamped
    return i, False


def solve_cascade(problem: Problem, x0: FloatArray | None = None) -> HqpSolution:
    """Lexicographic minimum-norm optimum of ``problem`` by the cascade (see module doc).

    Args:
        problem: a checked hierarchy.
        x0: (n,) optional warm start (a previous solution): seeds the DAQP QPs' active sets.
    """
    t_start = time.perf_counter()
    state = _Cascade(problem, x0)
    levels = problem.levels
    steps: list[tuple[int, bool, int, float]] = []  # rank, constrained, iterations, ms
    i = 0
    while i < len(levels):
        t0 = time.perf_counter()
        if levels[i].kind == "equality" and state.k > 0:
            j, clamped = _met_block(state, levels, i)
            if j > i:
                ms = (time.perf_counter() - t0) * 1e3 / (j - i)
                steps += [(lv.n_rows, clamped, 0, ms) for lv in levels[i:j]]
                i = j
                continue
        level = levels[i]
        rank, constrained, it0 = 0, False, state.iterations
        if level.kind != "empty" and state.k > 0:
            solve_level = state.equality if level.kind == "equality" else state.inequality
            rank, constrained = solve_level(level, level.label(i))
        steps.append((rank, constrained, state.iterations - it0, (time.perf_counter() - t0) * 1e3))
        i += 1
    state.minimum_norm()
    x = state.x
    violations = [level.violation(x) for level in levels]
    infos = [
        LevelInfo(level.name, level.kind, level.n_rows, v, rank, constrained, it, ms)
        for level, v, (rank, constrained, it, ms) in zip(levels, violations, steps, strict=True)
    ]
    return HqpSolution(
        x=x,
        level_violations=violations,
        status=Status.OPTIMAL,
        backend="cascade",
        levels=infos,
        time_ms=(time.perf_counter() - t_start) * 1e3,
        iterations=state.iterations,
        freedom=state.k,
    )
