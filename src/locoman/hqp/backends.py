"""Backend registry and the public entry point :func:`solve`."""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence

from numpy.typing import ArrayLike

from locoman.errors import UnknownChoice
from locoman.hqp.cascade import solve_cascade
from locoman.hqp.daqp_native import solve_daqp_native
from locoman.hqp.level import FloatArray, Level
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
