"""Backend registry and the public entry point :func:`solve`."""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence

import numpy as np
from numpy.typing import ArrayLike

from locoman.errors import UnknownChoice
from locoman.hqp.cascade import solve_cascade
from locoman.hqp.daqp_native import solve_daqp_equalities, solve_daqp_native, solve_daqp_rows
from locoman.hqp.level import FloatArray, Level, equality_levels, stacked_levels
from locoman.hqp.solution import HqpSolution
from locoman.hqp.validate import Problem, validate_problem, validate_start

Backend = Callable[[Problem, "FloatArray | None"], HqpSolution]

BACKENDS: dict[str, Backend] = {"cascade": solve_cascade, "daqp": solve_daqp_native}
"""Backends by name; ``"auto"`` resolves to :data:`DEFAULT_BACKEND`."""

DEFAULT_BACKEND = "cascade"
"""What ``"auto"`` runs: the cascade is correct on every test case and, on the whole-body
benchmark, faster than DAQP's hierarchical mode once the latter's answer is checked (see
docs/hqp.md)."""


def solve(
    levels: Sequence[Level],
    lb: ArrayLike | None = None,
    ub: ArrayLike | None = None,
    *,
    backend: str = "auto",
    x0: ArrayLike | HqpSolution | None = None,
) -> HqpSolution:
    """Solve a strict-priority hierarchy under hard bounds ``lb <= x <= ub``.

    Level i minimizes the squared norm of its violation without increasing the violation of
    any level above it; among all such optima the cascade returns the minimum-norm ``x``.

    Args:
        levels: highest priority first; all act on the same n variables.
        lb, ub: (n,) bounds, or scalars, or None (``-inf`` / ``+inf`` allowed per entry).
        backend: ``"auto"``, ``"cascade"`` or ``"daqp"``.
        x0: warm start, a previous solution or its ``x`` (n,); changes speed, not the answer.

    Returns:
        The :class:`HqpSolution`; ``time_ms`` covers validation and solve.

    Raises:
        InvalidProblem: malformed levels, bounds or warm start (message names level and row).
        UnknownChoice: unknown backend.
        HqpError: the backend failed on a well-formed problem.
    """
    t0 = time.perf_counter()
    name = DEFAULT_BACKEND if backend == "auto" else backend
    run = BACKENDS.get(name)
    if run is None:
        raise UnknownChoice("backend", backend, ["auto", *BACKENDS])
    problem = validate_problem(levels, lb, ub)
    start = None
    if x0 is not None:
        start = validate_start(x0.x if isinstance(x0, HqpSolution) else x0, problem.n)
    solution = run(problem, start)
    solution.time_ms = (time.perf_counter() - t0) * 1e3
    return solution


def solve_equalities(
    A: ArrayLike,
    b: ArrayLike,
    sizes: Sequence[int],
    names: Sequence[str],
    lb: ArrayLike,
    ub: ArrayLike,
    *,
    backend: str = "auto",
) -> HqpSolution:
    """`solve` of consecutive equality levels given as one stacked system ``A x = b`` (a
    controller's stack, at its control rate): level i is the next ``sizes[i]`` rows of A (m, n)
    and b (m,), named ``names[i]``; ``lb``, ``ub`` (n,) bounds.

    Same answer and errors as ``solve(equality_levels(A, b, sizes, names), lb, ub)``, which it
    is unless the backend is DAQP and the input is well formed (A and b finite, every level
    non-empty, the bounds consistent: one vectorized test each); then DAQP gets the stacked
    rows at once, without building the levels and the `Problem`.
    """

    def direct() -> HqpSolution | None:
        stacked = _well_formed(A, b, sizes, names, lb, ub)
        if stacked is None:
            return None
        a, r, lower, upper = stacked
        return solve_daqp_equalities(a, r, sizes, names, lower, upper)

    return _stacked(backend, direct, lambda: equality_levels(A, b, sizes, names), lb, ub)


def solve_rows(
    A: ArrayLike,
    lower: ArrayLike,
    upper: ArrayLike,
    sizes: Sequence[int],
    names: Sequence[str],
    lb: ArrayLike,
    ub: ArrayLike,
    *,
    backend: str = "auto",
) -> HqpSolution:
    """`solve` of consecutive levels given as one stacked system ``lower <= A x <= upper`` (a
    planner's iteration): level i is the next ``sizes[i]`` rows of A (m, n) and the sides (m,),
    named ``names[i]``; ``lb``, ``ub`` (n,) bounds.

    Same answer and errors as ``solve(stacked_levels(A, lower, upper, sizes, names), lb, ub)``,
    which it is unless the backend is DAQP and the input is well formed (A finite, every level
    non-empty, the sides and the bounds consistent: one vectorized test each); then DAQP gets
    the stacked rows at once, without building the levels and the `Problem`.
    """

    def direct() -> HqpSolution | None:
        """DAQP on the rows when well formed (`_well_formed` for A, the sizes and the
        bounds, `_consistent` for the sides); else None."""
        lo, hi = np.asarray(lower, dtype=float), np.asarray(upper, dtype=float)
        if lo.ndim != 1 or hi.shape != lo.shape:
            return None
        stacked = _well_formed(A, np.zeros(lo.shape[0]), sizes, names, lb, ub)
        if stacked is None or not _consistent(lo, hi):
            return None
        a, _, blo, bhi = stacked
        return solve_daqp_rows(a, lo, hi, sizes, names, blo, bhi)

    def levels() -> list[Level]:
        return stacked_levels(A, lower, upper, sizes, names)

    return _stacked(backend, direct, levels, lb, ub)


def _stacked(
    backend: str,
    direct: Callable[[], HqpSolution | None],
    levels: Callable[[], Sequence[Level]],
    lb: ArrayLike,
    ub: ArrayLike,
) -> HqpSolution:
    """A stacked system's solution: ``direct()`` (DAQP on the stacked arrays; None when they
    are not well formed) when the backend is DAQP, else `solve` of its ``levels()``, which
    says what is wrong; ``time_ms`` from this call."""
    t0 = time.perf_counter()
    name = DEFAULT_BACKEND if backend == "auto" else backend
    solution = direct() if name == "daqp" else None
    if solution is None:
        solution = solve(levels(), lb, ub, backend=backend)
    solution.time_ms = (time.perf_counter() - t0) * 1e3
    return solution


def _well_formed(
    A: ArrayLike,
    b: ArrayLike,
    sizes: Sequence[int],
    names: Sequence[str],
    lb: ArrayLike,
    ub: ArrayLike,
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray] | None:
    """``(A, b, lb, ub)`` as contiguous float arrays when they form a well-posed stacked
    system (else None: the checks of `solve` then say what is wrong)."""
    a, r = np.ascontiguousarray(A, dtype=float), np.asarray(b, dtype=float)
    lower, upper = np.asarray(lb, dtype=float), np.asarray(ub, dtype=float)
    if a.ndim != 2 or a.shape[1] == 0 or r.shape != (a.shape[0],):
        return None
    if lower.shape != (a.shape[1],) or upper.shape != lower.shape:
        return None
    if len(names) != len(sizes) or sum(sizes) != a.shape[0] or min(sizes, default=0) < 1:
        return None
    if not (np.isfinite(a).all() and np.isfinite(r).all()):
        return None
    if not _consistent(lower, upper):
        return None
    return a, r, lower, upper


def _consistent(lower: FloatArray, upper: FloatArray) -> bool:
    """Whether ``lower <= upper`` everywhere with no side unreachable: the comparison fails
    on NaN, then ``lower = +inf`` or ``upper = -inf`` show in the extremes."""
    return bool((lower <= upper).all() and lower.max() < np.inf and upper.min() > -np.inf)
