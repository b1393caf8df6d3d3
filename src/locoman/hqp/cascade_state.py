"""The state of Kanoun's cascade between levels, and how each level moves it
(`locoman.hqp.cascade` documents the algorithm)."""

from __future__ import annotations

from functools import cache
from itertools import accumulate
from types import ModuleType

import daqp
import numpy as np

from locoman.errors import HqpError
from locoman.hqp.cascade_algebra import (
    CLAMP_ROUNDS,
    COLD_WORK,
    DAQP_CONVEX,
    DAQP_EXIT,
    DAQP_INF,
    DAQP_PROX,
    DUAL_TOL,
    FEAS_TOL,
    POLISH_REG,
    RANK_TOL,
    VIOLATED_TOL,
    BoolArray,
    IntArray,
    _dormqr,
    _Hard,
    _RowSpace,
    _tall_solve,
    cascade_core,
)
from locoman.hqp.level import FloatArray, Level
from locoman.hqp.validate import Problem


@cache
def cascade_level() -> ModuleType:
    """`locoman.hqp.cascade_level`, imported on its first use (it imports numba)."""
    from locoman.hqp import cascade_level as level

    return level


@cache
def cascade_slack() -> ModuleType:
    """`locoman.hqp.cascade_slack`, imported on its first use (it imports numba)."""
    from locoman.hqp import cascade_slack as slack

    return slack


def slack_active_set(
    M: FloatArray,
    ax: FloatArray,
    lo: FloatArray,
    up: FloatArray,
    equal: BoolArray,
    hard: _Hard | None,
    cx: FloatArray,
    CZ: FloatArray,
    work_limit: float,
) -> tuple[FloatArray, int] | None:
    """dz (k,) of an inequality level's slack QP and the active set's iterations, by one
    compiled call (`locoman.hqp.cascade_slack.slack_qp`, whose arguments these are; ``hard``
    the hard constraints or None), or None when the compiled active set fails."""
    lo_h, up_h = (np.zeros(0), np.zeros(0)) if hard is None else hard.sides[:2]
    dz, iterations, optimal = cascade_slack().slack_qp(
        np.ascontiguousarray(M),
        ax,
        lo,
        up,
        equal,
        lo_h,
        up_h,
        cx,
        np.ascontiguousarray(CZ),
        work_limit,
        FEAS_TOL,
        DUAL_TOL,
        RANK_TOL,
    )
    return (dz, iterations) if optimal else None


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
        self.bounds = b  # the first block's rows are these variables' bounds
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
                self._hard = _Hard(*self.blocks[0], self.bounds)
            else:
                self._hard = _Hard(
                    np.vstack([blk[0] for blk in self.blocks]),
                    np.concatenate([blk[1] for blk in self.blocks]),
                    np.concatenate([blk[2] for blk in self.blocks]),
                    self.bounds,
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
    def _least_squares(self, E: FloatArray, f: FloatArray, hard: _Hard, where: str) -> FloatArray:
        """``min ||E dz - f||^2`` (E (q, k), f (q,)) under the hard constraints by DAQP, where
        the compiled active set from x (`locoman.hqp.cascade_level`) did not finish; returns
        dz (k,). A DAQP QP regularized by ``POLISH_REG`` proposes a working set that the
        active-set method polishes to the exact optimum; DAQP's proximal mode, exact but slow,
        if that fails."""
        H, g = E.T @ E, -(E.T @ f)
        reg = POLISH_REG * max(1.0, float(H.diagonal().max()))
        start = self._qp(H + reg * np.eye(self.k), g, None, where, convex=True)
        dz = self._active_set(
            E, f, hard, start, max_iter=2 * hard.C.shape[0] + 10, active=self.qp_active
        )
        if dz is not None:
            return dz
        return self._qp(H, g, None, where, convex=False)

    def _convex(self, E: FloatArray, f: FloatArray, where: str) -> FloatArray:
        """``min ||E dz - f||^2`` for E (q, k) of full column rank under the hard constraints:
        one strictly convex QP (DAQP); returns dz (k,)."""
        return self._qp(E.T @ E, -(E.T @ f), None, where, convex=True)

    def _active_set(
        self,
        E: FloatArray,
        f: FloatArray,
        hard: _Hard,
        start: FloatArray,
        *,
        max_iter: int,
        active: IntArray,
    ) -> FloatArray | None:
        """Primal active-set method for ``min ||E dz - f||^2`` under ``lo <= C (x + Z dz) <= up``
        (`cascade_core.active_set`), polishing a proposed ``start`` dz (k,).

        The working set is ``active`` (indices of hard constraints, e.g. those with a
        multiplier in the QP that gave ``start``), each at the side it is nearer. Each
        iteration takes the min-norm step to the least-squares optimum on the working set,
        stops at the first constraint that blocks it (which joins the set), or releases the
        constraint whose multiplier has the wrong sign. Returns None when the working set
        degenerates (dependent constraints) or after ``max_iter`` iterations.
        """
        core = cascade_core()
        C, lo, up = hard.C, hard.lo, hard.up
        Z = self.Z
        cx = hard.times(self._move(start))  # C (x + Z dz)
        with np.errstate(invalid="ignore"):  # inf - inf on free sides
            at_up = np.abs(up - cx) < np.abs(cx - lo)
        dz, status, iterations = core.active_set(
            np.ascontiguousarray(E),
            np.ascontiguousarray(f),
            np.ascontiguousarray(C if Z is None else hard.times(Z)),
            cx,
            lo,
            up,
            np.ascontiguousarray(start, dtype=float),
            active.astype(np.int64),
            at_up,
            max_iter,
            DUAL_TOL,
            RANK_TOL,
        )
        self.iterations += iterations
        return dz if status == core.OPTIMAL else None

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
        hard = self.hard()
        p = 0 if hard is None else hard.C.shape[0]
        ms = 0 if slack is None else slack[0].shape[0]
        nv = k + ms
        H = np.zeros((nv, nv))
        H[:k, :k] = Hz
        f = np.zeros(nv)
        f[:k] = fz
        # rows: the hard constraints in the freedom left, then the slack rows [M, I]
        A = np.zeros((p + ms, nv))
        bl, bu = np.empty(p + ms), np.empty(p + ms)
        if hard is not None:
            cx = hard.times(self.x)
            A[:p, :k] = hard.C if self.Z is None else hard.times(self.Z)
            np.subtract(hard.lo_tol if loosen else hard.lo, cx, out=bl[:p])
            np.subtract(hard.up_tol if loosen else hard.up, cx, out=bu[:p])
        if slack is not None:
            diagonal = np.arange(ms)
            H[k + diagonal, k + diagonal] = 1.0
            A[p:, :k] = slack[0]
            A[p + diagonal, k + diagonal] = 1.0
            bl[p:], bu[p:] = slack[1], slack[2]
        np.maximum(bl, -DAQP_INF, out=bl)
        np.minimum(bu, DAQP_INF, out=bu)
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
        self.qp_active = np.flatnonzero(np.asarray(info["lam"])[:p] != 0.0)
        return np.asarray(y[:k])

    # -- levels -----------------------------------------------------------------------------
    def _compiled_inputs(
        self,
    ) -> tuple[_Hard | None, FloatArray, FloatArray, tuple[FloatArray, ...], FloatArray]:
        """What `locoman.hqp.cascade_level` takes of the state: the hard constraints (or None),
        C (p, n), ``C Z`` (p, k), their sides (lo, up, lo_tol, up_tol, lo_act, up_act) and Z
        (n, k), all C order (p = 0 without hard constraints)."""
        hard = self.hard()
        Z = np.eye(self.n) if self.Z is None else np.ascontiguousarray(self.Z)
        if hard is None:
            empty = np.zeros(0)
            return None, np.zeros((0, self.n)), np.zeros((0, self.k)), (empty,) * 6, Z
        return (
            hard,
            np.ascontiguousarray(hard.C),
            np.ascontiguousarray(hard.C if self.Z is None else hard.times(self.Z)),
            hard.sides,
            Z,
        )

    def _settle(
        self,
        found: tuple[FloatArray, FloatArray, int, int],
        M: FloatArray,
        r: FloatArray,
        hard: _Hard | None,
        where: str,
    ) -> tuple[int, bool]:
        """Take a level's result from `locoman.hqp.cascade_level` (x, the new basis, rank,
        how): where it needs a QP (``NEEDS_QP``), the bounded least squares ``min ||M dz -
        r||^2`` by DAQP from the present x (strictly convex when rank = k). Returns (rank,
        needed more than least squares)."""
        kernel = cascade_level()
        x, Z_next, rank, how = found
        if rank == 0:
            return 0, False
        if how == kernel.NEEDS_QP and hard is not None:
            full = rank == self.k
            dz = self._convex(M, r, where) if full else self._least_squares(M, r, hard, where)
            x = self._move(dz)
        self.x = x
        self.Z = Z_next
        return rank, how != kernel.LEAST_SQUARES

    def equality_run(self, levels: list[Level], where: str) -> tuple[int, int, bool]:
        """Meet exactly, at once, the longest prefix of consecutive equality levels whose
        rows (m in all, m <= k) are independent in the freedom left and whose step keeps the
        hard constraints (clamped if needed). The step is the min-norm solution of the
        stacked rows (what the level-by-level cascade gives); when it breaks hard
        constraints, these are clamped (held at the side they break, then solved again, for
        at most ``CLAMP_ROUNDS`` rounds). Every level met is then met exactly, hence optimal.
        One QR of all the rows serves every prefix (a QR's leading columns are the QR of the
        leading rows). When no prefix can be met, the first level alone is optimized by
        least squares in the same compiled call (`locoman.hqp.cascade_level`; ``where``
        names it). Returns (levels met, rank fixed, needed more than least squares): 0
        levels met for the first level alone."""
        if len(levels) > 1:
            A = np.concatenate([lv.A for lv in levels])
            b = np.concatenate([lv.lower for lv in levels])
        else:
            A, b = levels[0].A, levels[0].lower
        M = A if self.Z is None else A @ self.Z  # C order: A is
        rhs = b - A @ self.x
        hard, C, CZ, sides, Z = self._compiled_inputs()
        ends = np.array(list(accumulate(lv.A.shape[0] for lv in levels)), dtype=np.int64)
        kernel = cascade_level()
        met, x, Z_next, rank, how, iterations, qr, tau = kernel.equality_run(
            M,
            rhs,
            ends,
            self.x,
            Z,
            C,
            CZ,
            sides,
            CLAMP_ROUNDS,
            2 * C.shape[0] + self.k + 10,
            DUAL_TOL,
            RANK_TOL,
            COLD_WORK,
        )
        self.iterations += iterations
        if met:
            self.x = x
            reflectors, t = np.asfortranarray(qr[:, :rank]), tau[:rank]
            if self.Z is None:  # the null space: Q's last k - m columns
                null = np.eye(self.k, self.k - rank, -rank, order="F")
                self.Z = _dormqr("L", "N", reflectors, t, null, 64 * self.k + 64)[0]
            else:
                self.Z = _dormqr("R", "N", reflectors, t, self.Z, 64 * self.n + 64)[0][:, rank:]
            return met, rank, how != kernel.LEAST_SQUARES
        first = int(ends[0])
        found = (x, Z_next, rank, how)
        rank, constrained = self._settle(found, M[:first], rhs[:first], hard, where)
        return 0, rank, constrained

    def equality(self, level: Level, where: str) -> tuple[int, bool]:
        """Optimize an equality level on its own (`equality_run` takes the levels that fit in
        the freedom left): one of full column rank (a posture task, which takes all the
        freedom left) by its normal equations, the others by `locoman.hqp.cascade_level`;
        returns (rank fixed, needed more than least squares)."""
        A = level.A
        M = A if self.Z is None else A @ self.Z
        r = level.lower - A @ self.x
        m, k = M.shape
        dz = _tall_solve(M, r) if m >= k else None
        if dz is not None:
            x_ls = self._move(dz)
            hard = self._broken(x_ls)
            if hard is not None:
                x_ls = self._move(self._convex(M, r, where))
            self.x = x_ls
            self.Z = np.zeros((self.n, 0), order="F")
            return k, hard is not None
        hard, C, CZ, sides, Z = self._compiled_inputs()
        *found, iterations = cascade_level().equality_level(
            np.ascontiguousarray(M),
            r,
            self.x,
            Z,
            C,
            CZ,
            sides,
            2 * C.shape[0] + k + 10,
            DUAL_TOL,
            RANK_TOL,
            COLD_WORK,
        )
        self.iterations += iterations
        return self._settle(tuple(found), M, r, hard, where)

    def inequality(self, level: Level, where: str) -> tuple[int, bool]:
        """Optimize an inequality level; returns (rank fixed, needed a QP)."""
        A, lo, up = level.A, level.lower, level.upper
        ax = A @ self.x
        gap = ax - ax.clip(lo, up)  # violation of each row
        needs_qp = float(np.abs(gap).max()) > FEAS_TOL * (1.0 + float(np.abs(ax).max()))
        M = A if self.Z is None else A @ self.Z
        equal = level.pinned
        if needs_qp:
            self.x = self._move(self._slack_qp(M, ax, lo, up, equal, where))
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

    def _slack_qp(
        self,
        M: FloatArray,
        ax: FloatArray,
        lo: FloatArray,
        up: FloatArray,
        equal: BoolArray,
        where: str,
    ) -> FloatArray:
        """dz (k,) of an inequality level's slack QP (`locoman.hqp.cascade_slack`): the
        compiled active set within ``COLD_WORK`` multiply-adds after its first iteration,
        DAQP when it fails."""
        hard = self.hard()
        if hard is None:
            cx, CZ = np.zeros(0), np.zeros((0, self.k))
        else:
            cx, CZ = hard.times(self.x), hard.C if self.Z is None else hard.times(self.Z)
        found = slack_active_set(M, ax, lo, up, equal, hard, cx, CZ, COLD_WORK)
        if found is not None:
            self.iterations += found[1]
            return found[0]
        Me = M[equal]
        ineq = ~equal
        slack = (M[ineq], lo[ineq] - ax[ineq], up[ineq] - ax[ineq]) if ineq.any() else None
        return self._qp(Me.T @ Me, -(Me.T @ (lo[equal] - ax[equal])), slack, where)

    def minimum_norm(self) -> None:
        """Move to the minimum-norm point of what is left: ``min ||x + Z dz||``."""
        if self.k == 0:
            return
        Z = self.Z
        target = -self.x if Z is None else -(Z.T @ self.x)
        x_mn = self._move(target)
        hard = self._broken(x_mn)
        if hard is not None:
            x_mn = self._move(self._convex(np.eye(self.k), target, "the minimum norm"))
        self.x = x_mn
