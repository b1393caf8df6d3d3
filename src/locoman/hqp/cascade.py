"""Kanoun's cascade: one level at a time in the null space of what the levels above fixed.

State, for n variables: a point ``x`` (n,) that satisfies everything fixed so far, and an
orthonormal basis ``Z`` (n, k) of the directions still free; every later step is ``x + Z dz``
with ``dz`` (k,). Bounds ``lb <= x <= ub`` and the kept inequality rows ``G x in [g_lo, g_up]``
are hard constraints of every step.

Per level (rows ``lower <= A x <= upper``, ``M = A Z`` (m, k)):

* equality level: the minimum-norm least-squares step ``dz`` of ``M dz = b - A x`` (QR with
  column pivoting of ``M'``); if ``x + Z dz`` breaks a hard constraint, one dense QP
  ``min ||M dz - r||^2`` under the hard constraints replaces it. Then ``Z <- Z null(M)``:
  every optimum of the level has the same ``A x`` (the cost is strictly convex in ``A x``), so
  fixing ``A x`` is exact.
* inequality level: if ``x`` already satisfies the rows, nothing moves; otherwise one dense QP
  ``min ||s||^2`` s.t. ``lower - A x <= M dz + s <= upper - A x`` and the hard constraints
  (equality rows of the level enter the cost directly). Then rows that ended violated, and
  equality rows, are fixed at their achieved value (they are on the same side at every optimum,
  Kanoun/Escande), and satisfied rows join the hard inequalities.
* last, the minimum-norm point ``min ||x + Z dz||^2`` of what is left (closed form when it
  keeps the hard constraints, else a QP), so that the answer is unique.

QPs go to DAQP's dense solver. Tolerances (all in the unit of the rows or of x):

* ``RANK_TOL`` 1e-10: a pivot ``|R_jj|`` of the QR of ``M'`` below ``1e-10 * max(1, |R_00|)``
  marks a row dependent on the rows before it (redundant or already fixed).
* ``FEAS_TOL`` 1e-9: a hard constraint counts as kept when broken by less than
  ``1e-9 * (1 + |bound|)``.
* ``VIOLATED_TOL`` 1e-6: an inequality row whose achieved violation exceeds it is fixed as an
  equality; below it the row stays an inequality widened to its achieved value (exact too,
  only larger), so the threshold affects speed, never the answer.
* ``REG`` 0: no Tikhonov weight on ``dz``; DAQP's proximal iterations (``eta_prox``) handle the
  semi-definite level QPs.
* DAQP's ``primal_tol`` 1e-8. When a level QP comes back infeasible, the hard constraints that
  the levels above fixed are numerically inconsistent by round-off: the QP is solved once more
  with them loosened by ``FEAS_TOL * (1 + |bound|)``, the same tolerance ``_feasible`` accepts.
"""

from __future__ import annotations

import time

import daqp
import numpy as np
from scipy.linalg import lapack

from locoman.errors import HqpError
from locoman.hqp.level import FloatArray, Level
from locoman.hqp.solution import HqpSolution, LevelInfo, Status
from locoman.hqp.validate import Problem

RANK_TOL = 1e-10
FEAS_TOL = 1e-9
VIOLATED_TOL = 1e-6
REG = 0.0
DAQP_INF = 1e30
DAQP_OPTIONS = {"primal_tol": 1e-8, "eta_prox": 1e-10, "eps_prox": 1e-2, "iter_limit": 20_000}
DAQP_EXIT = {
    -1: "infeasible",
    -2: "cycling",
    -3: "unbounded",
    -4: "iteration limit",
    -5: "nonconvex",
    -6: "overdetermined initial active set",
    -7: "time limit",
}


def _lower_tol(v: FloatArray) -> FloatArray:
    """``v - FEAS_TOL * (1 + |v|)``: a lower side loosened by the feasibility tolerance."""
    return v - FEAS_TOL * (1.0 + np.abs(v))


def _upper_tol(v: FloatArray) -> FloatArray:
    return v + FEAS_TOL * (1.0 + np.abs(v))


class _RowSpace:
    """Rank-revealing QR of ``M'`` (k, m): ``M' P = Q R``, with ``rank`` independent rows.

    ``Q``'s first ``rank`` columns span the row space of M, the others its null space.
    """

    __slots__ = ("perm", "qr", "rank", "tau")

    def __init__(self, M: FloatArray):
        qr, jpvt, tau, _, info = lapack.dgeqp3(M.T)
        if info != 0:  # pragma: no cover - LAPACK argument error
            raise HqpError(f"dgeqp3 failed (info {info})", backend="cascade")
        pivots = np.abs(qr.diagonal())
        small = pivots <= RANK_TOL * max(1.0, float(pivots[0]) if pivots.size else 0.0)
        self.rank = int(np.argmax(small)) if small.any() else int(pivots.size)
        self.qr, self.tau, self.perm = qr, tau, jpvt - 1

    def lstsq(self, r: FloatArray) -> FloatArray:
        """Coefficients y (rank,) in ``Q[:, :rank]`` of the min-norm least-squares ``M dz = r``."""
        rank = self.rank
        rp = r[self.perm]
        if rank == rp.shape[0]:
            y, _ = lapack.dtrtrs(self.qr[:rank, :rank], rp, lower=0, trans=1)
            return y
        L = np.triu(self.qr[:rank]).T  # (m, rank) full column rank: P'M Q1
        _, sol, _ = lapack.dgels(L, rp)
        return sol[:rank]

    def rotate(self, Z: FloatArray) -> FloatArray:
        """``Z Q`` (n, k) for Z (n, k) in Fortran order."""
        k = self.qr.shape[0]
        ntau = self.tau.shape[0]
        zq, _, info = lapack.dormqr(
            "R", "N", self.qr[:, :ntau], self.tau, Z, max(1, 64 * Z.shape[0]), overwrite_c=0
        )
        if info != 0:  # pragma: no cover - LAPACK argument error
            raise HqpError(f"dormqr failed (info {info}) on a {k}-dim basis", backend="cascade")
        return zq


class _Cascade:
    """The cascade's state between levels (see the module docstring)."""

    def __init__(self, problem: Problem, x0: FloatArray | None):
        self.n = problem.n
        self.x: FloatArray = np.clip(np.zeros(problem.n), problem.lb, problem.ub)
        self.Z: FloatArray | None = None  # None: identity (nothing fixed yet)
        self.x0 = x0
        b = problem.bounded
        self.bounds_all = b.shape[0] == problem.n
        self.bidx = b
        self.blo, self.bup = problem.lb[b], problem.ub[b]
        self.blo_tol, self.bup_tol = _lower_tol(self.blo), _upper_tol(self.bup)
        self.g_rows: list[FloatArray] = []
        self.g_lo: list[FloatArray] = []
        self.g_up: list[FloatArray] = []
        self._hard: tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray] | None = None
        self.iterations = 0

    @property
    def k(self) -> int:
        return self.n if self.Z is None else int(self.Z.shape[1])

    # -- hard constraints -------------------------------------------------------------------
    def _hard_rows(self) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
        """Stacked kept inequality rows ``(G, lo, up, lo_tol, up_tol)``."""
        if self._hard is None:
            lo, up = np.concatenate(self.g_lo), np.concatenate(self.g_up)
            self._hard = (np.vstack(self.g_rows), lo, up, _lower_tol(lo), _upper_tol(up))
        return self._hard

    def _keep(self, A: FloatArray, lo: FloatArray, up: FloatArray) -> None:
        self.g_rows.append(A)
        self.g_lo.append(lo)
        self.g_up.append(up)
        self._hard = None

    def _feasible(self, x: FloatArray) -> bool:
        """True when x (n,) keeps the bounds and the kept rows, within ``FEAS_TOL``."""
        if self.bidx.shape[0]:
            xb = x if self.bounds_all else x[self.bidx]
            if not (np.all(xb >= self.blo_tol) and np.all(xb <= self.bup_tol)):
                return False
        if self.g_rows:
            G, _, _, lo_t, up_t = self._hard_rows()
            g = G @ x
            return bool(np.all(g >= lo_t) and np.all(g <= up_t))
        return True

    # -- the dense QP -----------------------------------------------------------------------
    def _qp(
        self,
        Hz: FloatArray,
        fz: FloatArray,
        slack: tuple[FloatArray, FloatArray, FloatArray] | None,
        where: str,
    ) -> tuple[FloatArray, int]:
        """``min 1/2 dz'Hz dz + fz'dz + 1/2 ||s||^2`` s.t. ``lo <= Ms dz + s <= up`` (slack rows)
        and the hard constraints at ``x + Z dz``. Returns (dz (k,), iterations).

        Retried once with the hard constraints loosened by the feasibility tolerance when DAQP
        finds them infeasible (round-off in what the levels above fixed)."""
        try:
            return self._qp_once(Hz, fz, slack, where, loosen=False)
        except HqpError as e:
            if "exit flag -1 " not in str(e):
                raise
            return self._qp_once(Hz, fz, slack, where, loosen=True)

    def _qp_once(
        self,
        Hz: FloatArray,
        fz: FloatArray,
        slack: tuple[FloatArray, FloatArray, FloatArray] | None,
        where: str,
        *,
        loosen: bool,
    ) -> tuple[FloatArray, int]:
        """One attempt of `_qp`; ``loosen`` widens the hard constraints by ``FEAS_TOL``."""
        k, x, Z = self.k, self.x, self.Z
        ms = 0 if slack is None else slack[0].shape[0]
        nv = k + ms
        H = np.zeros((nv, nv))
        H[:k, :k] = Hz
        H[np.arange(k, nv), np.arange(k, nv)] = 1.0
        f = np.zeros(nv)
        f[:k] = fz
        rows: list[FloatArray] = []
        ups: list[FloatArray] = []
        los: list[FloatArray] = []
        n_simple = 0
        if self.bidx.shape[0]:
            blo, bup = (self.blo_tol, self.bup_tol) if loosen else (self.blo, self.bup)
            if Z is None:  # bounds on x are simple bounds on dz, DAQP's first entries
                n_simple = k
                los.append(self._spread(blo, -DAQP_INF) - x)
                ups.append(self._spread(bup, DAQP_INF) - x)
            else:
                rows.append(np.hstack([Z[self.bidx], np.zeros((self.bidx.shape[0], ms))]))
                los.append(blo - x[self.bidx])
                ups.append(bup - x[self.bidx])
        if slack is not None:
            Ms, lo_s, up_s = slack
            rows.append(np.hstack([Ms, np.eye(ms)]))
            los.append(lo_s)
            ups.append(up_s)
        if self.g_rows:
            G, g_lo, g_up, g_lo_tol, g_up_tol = self._hard_rows()
            if loosen:
                g_lo, g_up = g_lo_tol, g_up_tol
            GZ = G if Z is None else G @ Z
            rows.append(np.hstack([GZ, np.zeros((GZ.shape[0], ms))]))
            gx = G @ x
            los.append(g_lo - gx)
            ups.append(g_up - gx)
        C = np.vstack(rows) if rows else np.zeros((0, nv))
        bl = np.clip(np.concatenate(los), -DAQP_INF, DAQP_INF)
        bu = np.clip(np.concatenate(ups), -DAQP_INF, DAQP_INF)
        sense = np.zeros(bu.shape[0], dtype=np.intc)
        start = None
        if self.x0 is not None:
            dz0 = self.x0 - x if Z is None else Z.T @ (self.x0 - x)
            start = np.zeros(nv)
            start[:k] = dz0
            if slack is not None:
                v = slack[0] @ dz0
                start[k:] = np.clip(v, slack[1], slack[2]) - v
        y, _, flag, info = daqp.solve(H, f, C, bu, bl, sense, primal_start=start, **DAQP_OPTIONS)
        if flag < 1:
            raise HqpError(
                f"cascade: DAQP failed on {where}: exit flag {flag} "
                f"({DAQP_EXIT.get(flag, 'unknown')})",
                backend="cascade",
                problem={"H": H, "f": f, "A": C, "bupper": bu, "blower": bl, "n_simple": n_simple},
            )
        return np.asarray(y[:k]), int(info["iterations"])

    def _spread(self, v: FloatArray, fill: float) -> FloatArray:
        """Bound values on the bounded indices (nb,) spread to (n,), ``fill`` elsewhere."""
        if self.bounds_all:
            return v
        out = np.full(self.n, fill)
        out[self.bidx] = v
        return out

    # -- moves ------------------------------------------------------------------------------
    def _step(self, dz: FloatArray) -> None:
        self.x = self.x + (dz if self.Z is None else self.Z @ dz)

    def _fix(self, M: FloatArray, space: _RowSpace | None = None) -> int:
        """Restrict the free directions to ``null(M)`` (M (m, k)); returns the rank fixed."""
        space = space or _RowSpace(M)
        if space.rank:
            ZQ = space.rotate(np.eye(self.k, order="F") if self.Z is None else self.Z)
            self.Z = ZQ[:, space.rank :]
        return space.rank

    def equality(self, level: Level, where: str) -> tuple[int, bool]:
        """Optimize an equality level; returns (rank fixed, used a QP)."""
        A = level.A
        M = A if self.Z is None else A @ self.Z
        r = level.lower - A @ self.x
        space = _RowSpace(M)
        if space.rank == 0:
            return 0, False
        Z = np.eye(self.k, order="F") if self.Z is None else self.Z
        ZQ = space.rotate(Z)
        y = space.lstsq(r)
        x_ls = self.x + ZQ[:, : space.rank] @ y
        used_qp = not self._feasible(x_ls)
        if used_qp:
            dz, it = self._qp(M.T @ M + REG * np.eye(self.k), -(M.T @ r), None, where)
            self.iterations += it
            self._step(dz)
        else:
            self.x = x_ls
        self.Z = ZQ[:, space.rank :]
        return space.rank, used_qp

    def inequality(self, level: Level, where: str) -> tuple[int, bool]:
        """Optimize an inequality level; returns (rank fixed, used a QP)."""
        A, lo, up = level.A, level.lower, level.upper
        active = np.isfinite(lo) | np.isfinite(up)  # rows with nothing to keep are dropped
        if not active.all():
            A, lo, up = A[active], lo[active], up[active]
        ax = A @ self.x
        used_qp = bool(np.any(ax < _lower_tol(lo)) or np.any(ax > _upper_tol(up)))
        M = A if self.Z is None else A @ self.Z
        equal = lo == up
        if used_qp:
            Me = M[equal]
            Hz = Me.T @ Me + REG * np.eye(self.k)
            fz = -(Me.T @ (lo[equal] - ax[equal]))
            ineq = ~equal
            slack = (M[ineq], lo[ineq] - ax[ineq], up[ineq] - ax[ineq]) if ineq.any() else None
            dz, it = self._qp(Hz, fz, slack, where)
            self.iterations += it
            self._step(dz)
            ax = A @ self.x
        viol = np.maximum(lo - ax, 0.0) + np.maximum(ax - up, 0.0)
        held = equal | (viol > VIOLATED_TOL)
        kept = ~held
        if kept.any():
            self._keep(A[kept], np.minimum(lo[kept], ax[kept]), np.maximum(up[kept], ax[kept]))
        return (self._fix(M[held]) if held.any() else 0), used_qp

    def minimum_norm(self) -> bool:
        """Move to the minimum-norm point of what is left; returns True if it needed a QP."""
        if self.k == 0:
            return False
        Z = self.Z
        fz = self.x if Z is None else Z.T @ self.x
        x_mn = self.x - (fz if Z is None else Z @ fz)
        if self._feasible(x_mn):
            self.x = x_mn
            return False
        dz, it = self._qp(np.eye(self.k), fz, None, "the minimum-norm step")
        self.iterations += it
        self._step(dz)
        return True


def solve_cascade(problem: Problem, x0: FloatArray | None = None) -> HqpSolution:
    """Lexicographic minimum-norm optimum of ``problem`` by the cascade (see module doc).

    Args:
        problem: a checked hierarchy.
        x0: (n,) optional warm start (a previous solution): seeds each QP's active set.
    """
    t_start = time.perf_counter()
    state = _Cascade(problem, x0)
    steps: list[tuple[int, bool, int, float]] = []  # rank, qp, iterations, ms
    for i, level in enumerate(problem.levels):
        t0 = time.perf_counter()
        rank, used_qp, it0 = 0, False, state.iterations
        if level.kind != "empty" and state.k > 0:
            solve_level = state.equality if level.kind == "equality" else state.inequality
            rank, used_qp = solve_level(level, level.label(i))
        steps.append((rank, used_qp, state.iterations - it0, (time.perf_counter() - t0) * 1e3))
    state.minimum_norm()
    x = state.x
    violations = [level.violation(x) for level in problem.levels]
    infos = [
        LevelInfo(level.name, level.kind, level.n_rows, v, rank, used_qp, it, ms)
        for level, v, (rank, used_qp, it, ms) in zip(
            problem.levels, violations, steps, strict=False
        )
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
