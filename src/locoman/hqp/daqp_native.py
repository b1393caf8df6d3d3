"""DAQP's native hierarchical mode (``daqp.solve(None, None, A, ..., break_points=...)``).

DAQP solves the whole stack in one call: each level's rows are made soft (slack weight
``1/rho_soft``, 1e8 in hierarchical mode) on top of the levels above, which are hardened at
their achieved slack. The variable bounds enter as the first, always feasible, level.

DAQP's answer is not trusted. Its exit flag says whether it finished, not whether the point is
the lexicographic optimum, and on rank-deficient or contradicting rows it stops early (flag -6),
or returns lower levels worse than their optimum. So the violations are recomputed here and the
answer is:

* ``"optimal"`` only when it is certified without further solving: every level and every bound
  is met (each row within ``CERT_TOL * (1 + |side|)`` of the side it breaks, ``CERT_TOL`` 1e-6
  being DAQP's own primal tolerance), hence no level can do better;
* ``"uncertified"`` when DAQP finished (flag 1 or 2) but some level is left violated: its
  point is returned as is;
* a :class:`~locoman.errors.HqpError` when DAQP failed (negative flag).
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from itertools import accumulate, pairwise

import daqp
import numpy as np
from numpy.typing import NDArray

from locoman.errors import HqpError
from locoman.hqp.cascade_algebra import DAQP_EXIT, DAQP_INF
from locoman.hqp.level import FloatArray
from locoman.hqp.solution import HqpSolution, LevelInfo, Status
from locoman.hqp.validate import Problem

EQUALITY = 5  # DAQP sense of an equality row
CERT_TOL = 1e-6


def solve_daqp_native(problem: Problem, x0: FloatArray | None = None) -> HqpSolution:
    """Solve ``problem`` with DAQP's hierarchical mode; certify or flag the answer.

    Args:
        problem: a checked hierarchy.
        x0: (n,) optional warm start, passed to DAQP as its primal start.
    """
    t_start = time.perf_counter()
    n = problem.n
    levels = [lv for lv in problem.levels if lv.kind != "empty"]
    A = np.concatenate([lv.A for lv in levels]) if levels else np.zeros((0, n))
    lower = np.concatenate([problem.lb, *(lv.lower for lv in levels)])
    upper = np.concatenate([problem.ub, *(lv.upper for lv in levels)])
    sense = np.zeros(lower.shape[0], dtype=np.intc)
    if all(lv.kind == "equality" for lv in levels):
        sense[n:] = EQUALITY
    else:
        sense[n:] = np.where(lower[n:] == upper[n:], EQUALITY, 0)
    x, certified, achieved, iterations = _hierarchical(
        A, lower, upper, sense, [n] + [lv.n_rows for lv in levels], x0
    )
    met = iter(achieved)
    violations = [0.0 if lv.kind == "empty" else next(met) for lv in problem.levels]
    shapes = [(lv.name, lv.kind, lv.n_rows) for lv in problem.levels]
    return _solution(x, certified, shapes, violations, iterations, t_start)


def solve_daqp_equalities(
    A: FloatArray,
    b: FloatArray,
    sizes: Sequence[int],
    names: Sequence[str],
    lb: FloatArray,
    ub: FloatArray,
) -> HqpSolution:
    """`solve_daqp_native` of consecutive equality levels given as one stacked system
    ``A x = b``, without building a `Problem`: level i is the next ``sizes[i]`` rows.

    DAQP reweights rows of unequal norms (`balanced`).

    Args:
        A: (m, n) the stacked rows, finite.
        b: (m,) their right-hand sides, finite.
        sizes: rows of each level (each > 0, m in all).
        names: name of each level.
        lb, ub: (n,) well-formed variable bounds (``-inf`` / ``+inf`` where free).
    """
    t_start = time.perf_counter()
    x, certified, violations, iterations = _hierarchical(*_equalities(A, b, sizes, lb, ub), None)
    shapes = [(str(name), "equality", m) for name, m in zip(names, sizes, strict=True)]
    return _solution(x, certified, shapes, violations, iterations, t_start)


def solve_daqp_rows(
    A: FloatArray,
    lower: FloatArray,
    upper: FloatArray,
    sizes: Sequence[int],
    names: Sequence[str],
    lb: FloatArray,
    ub: FloatArray,
) -> HqpSolution:
    """`solve_daqp_native` of consecutive levels given as one stacked system
    ``lower <= A x <= upper``, without building a `Problem`: level i is the next ``sizes[i]``
    rows (DAQP gets the same arrays as from the levels, so the same answer).

    Args:
        A: (m, n) the stacked rows, finite.
        lower, upper: (m,) their well-formed sides (``-inf`` / ``+inf`` where free).
        sizes: rows of each level (each > 0, m in all).
        names: name of each level.
        lb, ub: (n,) well-formed variable bounds.
    """
    t_start = time.perf_counter()
    n = A.shape[1]
    pinned = lower == upper
    sense = np.zeros(n + A.shape[0], dtype=np.intc)
    sense[n:] = np.where(pinned, EQUALITY, 0)
    x, certified, violations, iterations = _hierarchical(
        A, np.concatenate([lb, lower]), np.concatenate([ub, upper]), sense, [n, *sizes], None
    )
    ends = list(accumulate(sizes))
    kinds = ["equality" if pinned[i:j].all() else "inequality" for i, j in pairwise([0, *ends])]
    shapes = [(str(nm), kind, m) for nm, kind, m in zip(names, kinds, sizes, strict=True)]
    return _solution(x, certified, shapes, violations, iterations, t_start)


def daqp_point(
    A: FloatArray, b: FloatArray, sizes: Sequence[int], lb: FloatArray, ub: FloatArray
) -> FloatArray:
    """x (n,) of `solve_daqp_equalities` (the same arguments but the names), neither checked
    nor wrapped in a solution: for a caller that certifies it itself (the exact law's
    proposal). Raises `HqpError` when DAQP fails."""
    return _point(_equalities(A, b, sizes, lb, ub), None)[0]


Stacked = tuple[FloatArray, FloatArray, FloatArray, NDArray[np.intc], list[int]]
"""A, lower, upper, sense, sizes of `_hierarchical`."""


def _equalities(
    A: FloatArray, b: FloatArray, sizes: Sequence[int], lb: FloatArray, ub: FloatArray
) -> Stacked:
    """`_hierarchical`'s arguments (A, lower, upper, sense, sizes) for equality levels."""
    n = A.shape[1]
    sense = np.full(n + A.shape[0], EQUALITY, dtype=np.intc)
    sense[:n] = 0
    return A, np.concatenate([lb, b]), np.concatenate([ub, b]), sense, [n, *sizes]


def balanced(A: FloatArray, b: FloatArray, sizes: Sequence[int]) -> tuple[FloatArray, FloatArray]:
    """Copies of the stacked levels ``A x = b`` (level i the next ``sizes[i]`` rows) with each
    level's rows rotated to one norm (`linalg_core.equal_level_norms`: an orthogonal
    transformation, the same least squares).

    DAQP's hierarchical mode scales every row of a level to unit norm, which reweights the
    level's least squares: measured on the controller's ticks, its answers are the exact
    optimum of the row-normalized levels to 1e-9, and the posture level, whose weighted
    momentum rows are 35 times longer than the posture's, ended 8 times (up to 25 times)
    above its optimum. On balanced rows the scaling is one factor a level, which changes no
    optimum. Imports numba (on the first call)."""
    from locoman.hqp.linalg_core import equal_level_norms

    A, b = np.array(A, dtype=float), np.array(b, dtype=float)
    equal_level_norms(A, b, np.array([0, *accumulate(sizes)], dtype=np.int64))
    return A, b


def _hierarchical(
    A: FloatArray,
    lower: FloatArray,
    upper: FloatArray,
    sense: NDArray[np.intc],
    sizes: list[int],
    x0: FloatArray | None,
) -> tuple[FloatArray, bool, list[float], int]:
    """DAQP's hierarchical solve of the bounds (``sizes[0] = n`` sides first, then the rows of
    A) and the levels (the next ``sizes[1:]`` rows of A, none empty); returns ``(x, certified,
    the levels' violations, iterations)``. ``lower`` and ``upper`` are modified (clipped to
    DAQP's infinity, which changes neither the answer nor the checks)."""
    n = sizes[0]
    x, A, ends, iterations = _point((A, lower, upper, sense, sizes), x0)
    # the bounds' and every level's rows at once: their distance to [lower, upper]
    value = np.concatenate([x, A @ x])
    side = np.minimum(np.maximum(value, lower), upper)
    gap = value - side
    certified = bool((np.abs(gap) <= CERT_TOL * (1.0 + np.abs(side))).all())
    rows = gap[n:]
    violations = np.add.reduceat(rows * rows, ends[:-1] - n).tolist() if len(sizes) > 1 else []
    return x, certified, violations, iterations


def _point(
    stack: Stacked, x0: FloatArray | None
) -> tuple[FloatArray, FloatArray, NDArray[np.intc], int]:
    """DAQP's hierarchical point of ``stack`` (`_hierarchical`'s arguments but x0): (x, A as
    DAQP read it, the break points, iterations); raises `HqpError` when DAQP fails."""
    A, lower, upper, sense, sizes = stack
    if not A.flags.writeable:  # DAQP's wrapper takes writable buffers only
        A = A.copy()
    np.maximum(lower, -DAQP_INF, out=lower)
    np.minimum(upper, DAQP_INF, out=upper)
    ends = np.array(list(accumulate(sizes)), dtype=np.intc)
    x, _, flag, info = daqp.solve(
        None, None, A, upper, lower, sense, break_points=ends, primal_start=x0
    )
    if flag < 1:
        raise HqpError(
            f"daqp: hierarchical solve failed: exit flag {flag} ({DAQP_EXIT.get(flag, 'unknown')})",
            backend="daqp",
            problem={
                "A": A,
                "bupper": upper,
                "blower": lower,
                "sense": sense,
                "break_points": ends,
            },
        )
    return np.asarray(x, dtype=float), A, ends, int(info["iterations"])


def _solution(
    x: FloatArray,
    certified: bool,
    shapes: list[tuple[str, str, int]],
    violations: list[float],
    iterations: int,
    t_start: float,
) -> HqpSolution:
    """The `HqpSolution` of DAQP's point ``x``; ``shapes`` are the levels' (name, kind, rows)."""
    return HqpSolution(
        x=x,
        level_violations=violations,
        status=Status.OPTIMAL if certified else Status.UNCERTIFIED,
        backend="daqp",
        levels=[
            LevelInfo(name, kind, m, v)
            for (name, kind, m), v in zip(shapes, violations, strict=True)
        ],
        time_ms=(time.perf_counter() - t_start) * 1e3,
        iterations=iterations,
    )
