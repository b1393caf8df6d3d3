"""Strict-priority equality levels under bounds: a primal active set on the bounds, warm started.

The problem of a controller tick: levels ``A_i x = b_i`` (least squares, highest first) and
hard bounds ``lb <= x <= ub``; the answer is the lexicographic optimum, the minimum-norm one
among ties (what `solve_cascade` returns).

* **Target of a working set.** With the bounds of a working set W held at their sides
  (``x_W`` fixed), the levels on the free variables are a hierarchy of equalities without
  constraints: the null-space cascade solves it in closed form (one rank-revealing QR per
  level, then the minimum-norm point of the freedom left). That is the target ``t(W)``.
* **Primal active set.** From a point within the bounds whose W entries sit on their sides,
  step toward ``t(W)``; a bound met on the way joins W and the step is taken again. At
  ``t(W)`` the certificate below either proves the point optimal or names a bound of W whose
  release improves a level without touching the levels above it. W starts from the previous
  tick's working set, which rarely changes: most ticks are one target and one certificate.
* **Certificate** (`locoman.hqp.certificate`): the KKT conditions of every level at the
  target, from the null spaces of the levels above (computed once per solve, shared by every
  round). Passing proves lexicographic optimality whatever produced x.

`solve_bounded` runs this method compiled first (`locoman.hqp.bounded_core`, one numba call
a solve); the Python loop here is its reference and its fallback. When a step or a
certificate meets degeneracy (dependent bounds in the null space, cycling), `solve_bounded`
hands the problem to the general cascade, warm started at the current point.

A bound is met within ``FEAS_TOL * (1 + |side|)``; the certificate's tolerances are in
`locoman.hqp.certificate`.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import partial
from itertools import accumulate

import numpy as np
from numpy.typing import NDArray

from locoman.errors import HqpError
from locoman.hqp.cascade import solve_cascade
from locoman.hqp.cascade_algebra import _dormqr, _exact_step, _margin, _RowSpace, _tall_solve
from locoman.hqp.certificate import NullSpaces, WorkingSet, certify
from locoman.hqp.daqp_native import balanced, daqp_point
from locoman.hqp.level import FloatArray, equality_levels
from locoman.hqp.solution import HqpSolution, LevelInfo, Status
from locoman.hqp.validate import validate_problem

MAX_ROUNDS = 60


def target(
    A: FloatArray,
    b: FloatArray,
    ends: list[int],
    x: FloatArray,
    held: NDArray[np.bool_],
    bases: dict[int, FloatArray] | None = None,
) -> FloatArray:
    """``t(W)``: the lexicographic minimum-norm optimum of the levels with the ``held``
    variables (n,) kept at their values in x (n,) and the others free, no bound. ``bases``
    receives the null-space bases of the free variables met on the way: key i, the basis of
    ``null(A_{<i})`` (``len(ends)``: of every level); nothing held, these are `certify`'s."""
    free: NDArray[np.bool_] | None = None  # None: every variable
    AF, rhs = A, b
    if held.any():
        free = ~held
        AF, rhs = A[:, free], b - A[:, held] @ x[held]
    nf = AF.shape[1]
    xf = np.zeros(nf)
    Z: FloatArray | None = None  # None: the identity (nothing fixed yet)
    bounds = list(zip([0, *ends[:-1]], ends, strict=True))
    i, k = 0, nf
    while i < len(bounds) and k > 0:
        if bases is not None and Z is not None:
            bases[i] = Z
        j, rows = i, 0  # the run of levels from i whose rows fit in the freedom left
        while j < len(bounds) and rows + bounds[j][1] - bounds[j][0] <= k:
            rows += bounds[j][1] - bounds[j][0]
            j += 1
        if j > i:  # met exactly at once when the run's rows are independent
            start, end = bounds[i][0], bounds[j - 1][1]
            run = AF[start:end]
            exact = _exact_step(run if Z is None else run @ Z, rhs[start:end] - run @ xf)
            if exact is not None:
                dz, qr, tau = exact
                if Z is None:  # the null space: Q's last k - rows columns
                    xf = dz
                    rest = np.eye(k, k - rows, -rows, order="F")
                    Z = _dormqr("L", "N", qr, tau, rest, 64 * nf + 64)[0]
                else:
                    xf = xf + Z @ dz
                    Z = _dormqr("R", "N", qr, tau, Z, 64 * nf + 64)[0][:, rows:]
                i, k = j, k - rows
                continue
        start, end = bounds[i]
        i += 1
        level = AF[start:end]
        M = level if Z is None else level @ Z
        r = rhs[start:end] - level @ xf
        if M.shape[0] >= k:
            tall = _tall_solve(M, r)
            if tall is not None:  # full column rank: no freedom left
                xf = xf + (tall if Z is None else Z @ tall)
                Z, k = np.zeros((nf, 0), order="F"), 0
                break
        space = _RowSpace(M)
        if space.rank == 0:
            continue
        ZQ = space.rotate(np.eye(nf, order="F") if Z is None else Z)
        xf = xf + ZQ[:, : space.rank] @ space.coefficients(r)
        Z, k = ZQ[:, space.rank :], k - space.rank
    if bases is not None:
        bases[len(bounds) if i == len(bounds) else i] = np.eye(nf, order="F") if Z is None else Z
    if k:
        xf = np.zeros(nf) if Z is None else xf - Z @ (Z.T @ xf)
    if free is None:
        return xf
    out = x.copy()
    out[free] = xf
    return out


@dataclass
class BoundedResult:
    """What `active_set` found: ``x`` (n,), its ``work`` set, ``rounds`` (targets computed),
    and ``optimal`` (False: degenerate or out of rounds; x is then feasible, not certified)."""

    x: FloatArray
    work: WorkingSet
    rounds: int
    optimal: bool


def active_set(
    A: FloatArray,
    b: FloatArray,
    ends: list[int],
    lb: FloatArray,
    ub: FloatArray,
    *,
    work: WorkingSet,
    x0: FloatArray | None,
    alternatives: Sequence[Callable[[], WorkingSet | None]] = (),
) -> BoundedResult:
    """The primal active set of the module docstring from the working set ``work`` and the
    point ``x0`` (clipped into the bounds; zero if None). When ``work``'s target is not the
    optimum, the working sets that ``alternatives`` propose (other likely ones) are tried at
    once, in turn, before the one-bound-at-a-time steps."""
    n = A.shape[1]
    work = _finite(work, lb, ub)
    held = np.zeros(n, dtype=bool)
    upper = np.zeros(n, dtype=bool)
    held[work.index], upper[work.index] = True, work.upper
    x = np.zeros(n) if x0 is None else np.array(x0, dtype=float)
    np.clip(x, lb, ub, out=x)
    x[held] = np.where(upper[held], ub[held], lb[held])
    spaces = NullSpaces(A, ends)  # shared by every certificate of this solve
    for rounds in range(1, MAX_ROUNDS + 1):
        bases: dict[int, FloatArray] | None = None if held.any() else {}
        t = target(A, b, ends, x, held, bases)
        if bases is not None:
            spaces.seed(bases)
        d = t - x
        block, alpha = -1, np.inf  # t within the bounds: nothing blocks the step
        if ((t > ub) | (t < lb)).any():
            with np.errstate(divide="ignore", invalid="ignore"):
                ratio = np.where(d > 0.0, (ub - x) / d, np.where(d < 0.0, (lb - x) / d, np.inf))
            ratio[held | (np.abs(d) <= 1e-15 * (1.0 + np.abs(x)))] = np.inf
            block = int(np.argmin(ratio))
            alpha = float(ratio[block])
        if alpha < 1.0 and rounds == 1:
            guess = _first_guess((A, b, ends, lb, ub), alternatives, spaces)
            if guess is not None:
                return guess
        if alpha < 1.0:  # a bound on the way joins the working set
            x = x + max(alpha, 0.0) * d
            held[block], upper[block] = True, bool(d[block] > 0.0)
            x[block] = ub[block] if upper[block] else lb[block]
            continue
        x = np.clip(t, lb, ub)
        current = _working(held, upper)
        pinned = lb[current.index] == ub[current.index]
        verdict = certify(A, b, ends, x, current, pinned, spaces)
        if verdict.optimal:
            return BoundedResult(x, current, rounds, True)
        if rounds == 1:
            guess = _first_guess((A, b, ends, lb, ub), alternatives, spaces)
            if guess is not None:
                return guess
        if verdict.release is None or verdict.release.size == 0:
            return BoundedResult(x, current, rounds, False)
        held[current.index[verdict.release]] = False
    return BoundedResult(x, _working(held, upper), MAX_ROUNDS, False)


def _working(held: NDArray[np.bool_], upper: NDArray[np.bool_]) -> WorkingSet:
    """The held bounds (n,) and their sides as a working set."""
    index = np.flatnonzero(held)
    return WorkingSet(index, upper[index])


Stacked = tuple[FloatArray, FloatArray, list[int], FloatArray, FloatArray]
"""A, b, ends, lb, ub of `active_set`."""


def _first_guess(
    problem: Stacked, alternatives: Sequence[Callable[[], WorkingSet | None]], spaces: NullSpaces
) -> BoundedResult | None:
    """The first of the proposed working sets whose target is proven optimal, else None."""
    for tries, propose in enumerate(alternatives, start=2):
        work = propose()
        guess = None if work is None else _guess(problem, work, spaces)
        if guess is not None:
            return BoundedResult(guess[0], guess[1], tries, True)
    return None


def _guess(
    problem: Stacked, work: WorkingSet, spaces: NullSpaces
) -> tuple[FloatArray, WorkingSet] | None:
    """The target of ``work`` when it is within the bounds and `certify` proves it optimal;
    else None."""
    A, b, ends, lb, ub = problem
    n = A.shape[1]
    work = _finite(work, lb, ub)
    held = np.zeros(n, dtype=bool)
    held[work.index] = True
    x = np.zeros(n)
    x[work.index] = np.where(work.upper, ub[work.index], lb[work.index])
    bases: dict[int, FloatArray] | None = None if held.any() else {}
    t = target(A, b, ends, x, held, bases)
    if bases is not None:
        spaces.seed(bases)
    if (t > ub + _margin(ub)).any() or (t < lb - _margin(lb)).any():
        return None
    t = np.clip(t, lb, ub)
    pinned = lb[work.index] == ub[work.index]
    return (t, work) if certify(A, b, ends, t, work, pinned, spaces).optimal else None


def _finite(work: WorkingSet, lb: FloatArray, ub: FloatArray) -> WorkingSet:
    """``work`` without the bounds that are infinite at its side."""
    keep = np.where(work.upper, np.isfinite(ub[work.index]), np.isfinite(lb[work.index]))
    return WorkingSet(work.index[keep], work.upper[keep])


def solve_bounded(
    A: FloatArray,
    b: FloatArray,
    sizes: list[int],
    names: list[str],
    lb: FloatArray,
    ub: FloatArray,
    *,
    warm: tuple[WorkingSet, ...] = (),
    x0: FloatArray | None = None,
    daqp_first: bool = False,
    compiled: bool = True,
) -> tuple[HqpSolution, WorkingSet]:
    """The lexicographic optimum of consecutive equality levels of ``A x = b`` (level i the
    next ``sizes[i]`` rows, named ``names[i]``) under ``lb <= x <= ub``.

    First by the compiled active set (`locoman.hqp.bounded_core`, unless ``compiled`` is
    False) from ``warm[0]`` (the last tick's working set; DAQP's hierarchical answer's when
    ``daqp_first``: when the working set changes from tick to tick it is most often right)
    and ``x0`` (the last tick's x), ``warm[1]`` tried at once when that fails. When it does
    not certify its answer (or not ``compiled``: the reference of the compiled loop's tests),
    by `active_set` from the working sets ``warm`` (latest first) and the bounds active at
    DAQP's answer, tried in turn as starts: the last tick's, DAQP's, the one before (DAQP's
    first when ``daqp_first``); else by the general cascade; DAQP's hierarchical mode,
    checked by `certify`, if the cascade fails. Returns the solution and its working set (the
    next warm start). Inputs must be well formed (finite, ``lb <= ub``)."""
    t0 = time.perf_counter()
    if compiled:
        proposed = warm[:2]
        if daqp_first:
            proposed = (
                _active(daqp_x(A, b, sizes, names, lb, ub), lb, ub),
                *warm[:1],
            )
        fast = _compiled((A, b, sizes, names, lb, ub), proposed, x0)
        if fast is not None:
            fast[0].time_ms = (time.perf_counter() - t0) * 1e3
            return fast
    ends = list(accumulate(sizes))

    def daqp() -> WorkingSet:
        return _active(daqp_x(A, b, sizes, names, lb, ub), lb, ub)

    starts: list[Callable[[], WorkingSet | None]] = [partial(_given, w) for w in warm[:2]]
    starts.insert(0 if daqp_first else min(1, len(starts)), daqp)
    first = starts[0]() or WorkingSet.empty()
    result = active_set(A, b, ends, lb, ub, work=first, x0=x0, alternatives=starts[1:])
    x, status, backend = result.x, Status.OPTIMAL, "bounded"
    if not result.optimal:
        levels = equality_levels(A, b, sizes, names)
        try:
            x, backend = solve_cascade(validate_problem(levels, lb, ub), result.x).x, "cascade"
        except HqpError:
            x, backend = daqp_x(A, b, sizes, names, lb, ub), "daqp"
            active = _active(x, lb, ub)
            pinned = lb[active.index] == ub[active.index]
            if not certify(A, b, ends, x, active, pinned).optimal:
                status = Status.UNCERTIFIED
    violations = np.add.reduceat((A @ x - b) ** 2, [0, *ends[:-1]]).tolist()
    solution = _solution(x, violations, sizes, names, status, backend, result.rounds)
    solution.time_ms = (time.perf_counter() - t0) * 1e3
    return solution, (result.work if result.optimal else _active(x, lb, ub))


def daqp_x(
    A: FloatArray,
    b: FloatArray,
    sizes: list[int],
    names: list[str],
    lb: FloatArray,
    ub: FloatArray,
) -> FloatArray:
    """DAQP's hierarchical answer (n,) to the levels, their rows balanced first (`balanced`:
    unbalanced, DAQP reweights them); unchecked (`daqp_point`): its callers certify."""
    A, b = balanced(A, b, sizes)
    return daqp_point(A, b, sizes, lb, ub)


def _solution(
    x: FloatArray,
    violations: list[float],
    sizes: list[int],
    names: list[str],
    status: Status,
    backend: str,
    rounds: int,
) -> HqpSolution:
    """The solution x (n,) with its levels' squared residuals ``violations``."""
    return HqpSolution(
        x=x,
        level_violations=violations,
        status=status,
        backend=backend,
        levels=[
            LevelInfo(name, "equality", size, v)
            for name, size, v in zip(names, sizes, violations, strict=True)
        ],
        iterations=rounds,
    )


def _given(work: WorkingSet) -> WorkingSet:
    """``work`` (a start proposed as is)."""
    return work


def _active(x: FloatArray, lb: FloatArray, ub: FloatArray) -> WorkingSet:
    """The bounds x (n,) sits on (within ``FEAS_TOL``), as a working set."""
    held, upper = active_masks(x, lb, ub)
    index = np.flatnonzero(held)
    return WorkingSet(index, upper[index])


def active_masks(
    x: FloatArray, lb: FloatArray, ub: FloatArray
) -> tuple[NDArray[np.bool_], NDArray[np.bool_]]:
    """The bounds x (n,) sits on (within ``FEAS_TOL``) as masks (n,): held, at the upper side."""
    with np.errstate(invalid="ignore"):  # inf - inf: never active
        at_up = np.isfinite(ub) & (ub - x <= _margin(ub))
        at_lo = np.isfinite(lb) & (x - lb <= _margin(lb)) & ~at_up
    return at_up | at_lo, at_up


def _compiled(
    problem: tuple[FloatArray, FloatArray, list[int], list[str], FloatArray, FloatArray],
    warm: tuple[WorkingSet, ...],
    x0: FloatArray | None,
) -> tuple[HqpSolution, WorkingSet] | None:
    """`solve_bounded` of ``problem`` (A, b, sizes, names, lb, ub) by the compiled active set
    (`locoman.hqp.bounded_core`) from the working sets ``warm[:2]`` and x0; None when it does
    not certify its answer."""
    A, b, sizes, names, lb, ub = problem
    n = A.shape[1]
    empty = WorkingSet.empty()
    held, upper = _masks(warm[0] if warm else empty, n)
    second = _masks(warm[1] if len(warm) > 1 else empty, n)
    starts = np.array([0, *accumulate(sizes)], dtype=np.int64)
    fast = compiled_active_set(A, b, starts, lb, ub, x0, (held, upper), second)
    if fast is None:
        return None
    x, rounds, violations = fast
    solution = _solution(x, violations.tolist(), sizes, names, Status.OPTIMAL, "bounded", rounds)
    index = np.flatnonzero(held)
    return solution, WorkingSet(index, upper[index])


Masks = tuple[NDArray[np.bool_], NDArray[np.bool_]]
"""A working set as masks (n,): held, at the upper side."""


def compiled_active_set(
    A: FloatArray,
    b: FloatArray,
    starts: NDArray[np.int64],
    lb: FloatArray,
    ub: FloatArray,
    x0: FloatArray | None,
    first: Masks,
    second: Masks,
    rounds: int = MAX_ROUNDS,
) -> tuple[FloatArray, int, FloatArray] | None:
    """`locoman.hqp.bounded_core.active_set_core` from the working set ``first`` (its masks
    updated in place to the answer's) and x0, ``second`` tried at once when that fails, at
    most ``rounds`` targets; level i the rows ``starts[i]:starts[i+1]``. Returns (x, targets
    computed, the levels' squared residuals), None when it does not certify its answer."""
    from locoman.hqp.bounded_core import active_set_core  # imports numba: on the first call

    x, rounds, optimal, violations = active_set_core(
        np.ascontiguousarray(A, dtype=float),
        np.ascontiguousarray(b, dtype=float),
        starts,
        np.ascontiguousarray(lb, dtype=float),
        np.ascontiguousarray(ub, dtype=float),
        np.zeros(A.shape[1]) if x0 is None else np.ascontiguousarray(x0, dtype=float),
        *first,
        *second,
        rounds,
    )
    return (x, rounds, violations) if optimal else None


def _masks(work: WorkingSet, n: int) -> Masks:
    """The working set as masks (n,): held, at the upper side."""
    held, upper = np.zeros(n, dtype=bool), np.zeros(n, dtype=bool)
    held[work.index], upper[work.index] = True, work.upper
    return held, upper
