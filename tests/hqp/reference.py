"""Brute-force reference for strict-priority hierarchies, independent of ``locoman.hqp``.

Nothing here is shared with the package: no null space, no elimination, no DAQP. Each level is
one full-space slack QP solved by ProxQP (proxsuite, an augmented-Lagrangian solver)::

    min_{x, s} ||s||^2   s.t.  lower_i <= A_i x + s <= upper_i,
                               lb <= x <= ub,
                               every level j above i kept at what it achieved

where a row of level j is kept at its achieved value ``A_j x_j`` when it is an equality row or
was violated (``w > VIOLATED``), and otherwise as ``lower_j - widen <= A_j x <= upper_j + widen``
(``widen`` absorbs the QP tolerance). A last QP returns the minimum-norm ``x`` in the final set.
``optima`` (the per-level optimal violations) is what the tests compare with.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import proxsuite

EPS_ABS = (1e-10, 1e-9, 1e-8)  # tried in turn: ProxQP may stall at the tightest
MAX_ITER = 2_000  # outer iterations per try ...
MAX_ITER_IN = 200  # ... and inner ones per outer: without these bounds one try took 2.6 million
# inner iterations (46 s, no answer) on a hierarchy that the next tolerance solves in 52
WIDEN = 1e-9
VIOLATED = 1e-6
BIG = 1e20  # proxsuite's stand-in for an infinite side


@dataclass
class Reference:
    """``x`` (n,) minimum-norm lexicographic optimum; ``optima`` each level's optimal violation."""

    x: np.ndarray
    optima: list[float]


def row_violation(A: np.ndarray, lower: np.ndarray, upper: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Per-row distance of ``A x`` to ``[lower, upper]`` (m,)."""
    r = A @ x
    return np.maximum(lower - r, 0.0) + np.maximum(r - upper, 0.0)


def _qp(H, rows, lb, ub, start):
    """min 1/2 y'Hy s.t. ``lo <= C y <= up`` for (C, lo, up) in rows, ``lb <= y <= ub``."""
    nv = H.shape[0]
    C = np.vstack([r[0] for r in rows]) if rows else np.zeros((0, nv))
    lo = np.concatenate([r[1] for r in rows]) if rows else np.zeros(0)
    up = np.concatenate([r[2] for r in rows]) if rows else np.zeros(0)
    eq = lo == up
    for eps in EPS_ABS:
        qp = proxsuite.proxqp.dense.QP(nv, int(eq.sum()), int((~eq).sum()), box_constraints=True)
        qp.settings.eps_abs = eps
        qp.settings.eps_rel = 0.0
        qp.settings.eps_primal_inf = 1e-15
        qp.settings.eps_dual_inf = 1e-15
        qp.settings.max_iter = MAX_ITER
        qp.settings.max_iter_in = MAX_ITER_IN
        qp.settings.initial_guess = proxsuite.proxqp.InitialGuess.WARM_START
        qp.init(
            H,
            np.zeros(nv),
            C[eq],
            lo[eq],
            C[~eq],
            np.clip(lo[~eq], -BIG, BIG),
            np.clip(up[~eq], -BIG, BIG),
            np.clip(lb, -BIG, BIG),
            np.clip(ub, -BIG, BIG),
        )
        qp.solve(start, None, None)
        if qp.results.info.status == proxsuite.proxqp.QPSolverOutput.PROXQP_SOLVED:
            return qp.results.x
    raise RuntimeError(f"reference QP failed: {qp.results.info.status}")


def reference_solve(levels, n: int, lb=None, ub=None) -> Reference:
    """Lexicographic optimum of ``levels`` (list of (A, lower, upper)) under hard bounds."""
    lb = np.full(n, -np.inf) if lb is None else np.asarray(lb, float)
    ub = np.full(n, np.inf) if ub is None else np.asarray(ub, float)
    fixed: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []
    optima: list[float] = []
    x = np.clip(np.zeros(n), lb, ub)
    for A, lower, upper in levels:
        A = np.asarray(A, float).reshape(-1, n)
        lower, upper = np.asarray(lower, float), np.asarray(upper, float)
        m = A.shape[0]
        if m == 0:
            optima.append(0.0)
            continue
        nv = n + m
        H = np.zeros((nv, nv))
        H[n:, n:] = 2.0 * np.eye(m)
        rows = [(np.hstack([Af, np.zeros((Af.shape[0], m))]), lf, uf) for Af, lf, uf in fixed]
        rows.append((np.hstack([A, np.eye(m)]), lower, upper))
        box_lo = np.concatenate([lb, np.full(m, -np.inf)])
        box_up = np.concatenate([ub, np.full(m, np.inf)])
        start = np.concatenate([x, row_violation(A, lower, upper, x)])
        x = _qp(H, rows, box_lo, box_up, start)[:n]
        w = row_violation(A, lower, upper, x)
        optima.append(float(w @ w))
        held = (lower == upper) | (w > VIOLATED)
        value = A @ x
        margin = WIDEN * (1 + np.abs(value))
        fixed.append(
            (
                A,
                np.where(held, value, np.minimum(lower, value) - margin),
                np.where(held, value, np.maximum(upper, value) + margin),
            )
        )
    x = _qp(2.0 * np.eye(n), fixed, lb, ub, x)
    return Reference(x=x, optima=optima)
