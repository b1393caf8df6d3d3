"""The compiled active set (`locoman.hqp.bounded_core`, the default path of `solve_bounded`)
against the Python loop it replaces (``compiled=False``), on the controller's own ticks and on
random hierarchies with bounds, rank-deficient and contradicting levels; its answers also
pass the Python certificate (`locoman.hqp.certificate.certify`), computed independently."""

from itertools import accumulate

import numpy as np
import pytest

from locoman.bench.control import control_tick_benchmark
from locoman.hqp import bounded, solve_equalities
from locoman.hqp.bounded import solve_bounded
from locoman.hqp.certificate import certify
from locoman.hqp.warm_bounded import WarmBounded
from locoman.robots import Robot

from .test_bounded import _draw

NORM_TOL = 1e-9  # levels' residual norms: |r - r_ref| <= NORM_TOL * max(1, r_ref)
X_TOL = 1e-9  # the solution (unique: the minimum-norm lexicographic optimum)


def _record(motion: str) -> list[tuple]:
    """The law's problems ``(A, b, sizes, names, lb, ub)`` of every tick of a one-step walk
    of ``locoman bench control``'s ``motion``."""
    solve, problems = WarmBounded.solve, []

    def recording(self, A, b, sizes, names, lb, ub):
        problems.append((A.copy(), b.copy(), list(sizes), list(names), lb.copy(), ub.copy()))
        return solve(self, A, b, sizes, names, lb, ub)

    WarmBounded.solve = recording  # type: ignore[method-assign]
    try:
        control_tick_benchmark(Robot(), law="hqp", motion=motion, steps=1, check=False)
    finally:
        WarmBounded.solve = solve  # type: ignore[method-assign]
    return problems


def _agree(fast, ref, A, b, sizes, lb, ub) -> None:
    """Same level residual norms and x; fast's x inside the bounds and certified by Python."""
    solution, work = fast
    r, r_ref = np.sqrt(solution.level_violations), np.sqrt(ref.level_violations)
    assert np.all(np.abs(r - r_ref) <= NORM_TOL * np.maximum(1.0, r_ref)), (r, r_ref)
    assert np.abs(solution.x - ref.x).max() <= X_TOL * max(1.0, np.abs(ref.x).max())
    assert np.all(solution.x >= lb) and np.all(solution.x <= ub)
    pinned = lb[work.index] == ub[work.index]
    assert certify(A, b, list(accumulate(sizes)), solution.x, work, pinned).optimal


@pytest.mark.parametrize("motion", ["normal", "conflicting"])
def test_the_compiled_loop_gives_the_python_loops_answer_on_every_controller_tick(motion):
    """Every tick of a walk (the law's warm starts, replayed): the compiled loop certifies
    its answer itself (no fallback) and it is the Python loop's."""
    problems = _record(motion)
    assert len(problems) > 200
    warm, x0, daqp_first = (), None, False
    for A, b, sizes, names, lb, ub in problems:
        ref, work = solve_bounded(
            A, b, sizes, names, lb, ub, warm=warm, x0=x0, daqp_first=daqp_first, compiled=False
        )
        first = warm
        if daqp_first:
            daqp = bounded.daqp_x(A, b, sizes, names, lb, ub)
            first = (bounded._active(daqp, lb, ub), *warm[:1])
        fast = bounded._compiled((A, b, sizes, names, lb, ub), first, x0)
        assert fast is not None, "the compiled loop did not certify a controller tick"
        _agree(fast, ref, A, b, sizes, lb, ub)
        warm, x0, daqp_first = (work, *warm[:1]), ref.x, ref.iterations > 1


def test_the_warm_sequence_is_solve_bounded_with_the_laws_warm_starts():
    """`WarmBounded` (the law's path: masks, one compiled call a tick) on every tick of the
    conflicting walk gives `solve_bounded`'s answer with the law's warm starts (the last two
    ticks' working sets, the last x, DAQP first after a tick of more than one target), and
    the same working set."""
    problems = _record("conflicting")
    sequence = WarmBounded(problems[0][0].shape[1])
    warm, x0, daqp_first = (), None, False
    for A, b, sizes, names, lb, ub in problems:
        ref, work = solve_bounded(
            A, b, sizes, names, lb, ub, warm=warm, x0=x0, daqp_first=daqp_first
        )
        x = sequence.solve(A, b, sizes, names, lb, ub)
        assert np.abs(x - ref.x).max() <= 1e-12 * max(1.0, np.abs(ref.x).max())
        assert sequence.solution is not None and sequence.solution.optimal
        assert sequence.solution.level_violations == pytest.approx(
            ref.level_violations, rel=1e-9, abs=1e-15
        )
        np.testing.assert_array_equal(sequence.work.index, work.index)
        np.testing.assert_array_equal(sequence.work.upper, work.upper)
        warm, x0, daqp_first = (work, *warm[:1]), ref.x, ref.iterations > 1


@pytest.mark.parametrize("seed", range(40))
def test_random_hierarchies_give_the_python_loops_and_the_cascades_optimum(seed):
    """Bounds (some pinned), duplicated rows, a level contradicting the one above: cold and
    warm started from the optimum's working set with a random x0."""
    A, b, sizes, lb, ub = _draw(seed, pin=seed % 2 == 1)
    names = [f"level {i}" for i in range(len(sizes))]
    ref, work = solve_bounded(A, b, sizes, names, lb, ub, compiled=False)
    cascade = solve_equalities(A, b, sizes, names, lb, ub, backend="cascade")
    r, r_cascade = np.sqrt(ref.level_violations), np.sqrt(cascade.level_violations)
    assert np.all(np.abs(r - r_cascade) <= 1e-7 * np.maximum(1.0, r_cascade))
    x0 = np.random.default_rng(seed).uniform(lb.clip(-1), ub.clip(max=1))
    for warm, start in [((), None), ((work,), x0)]:
        fast = bounded._compiled((A, b, sizes, names, lb, ub), warm, start)
        assert fast is not None
        _agree(fast, ref, A, b, sizes, lb, ub)


def test_the_row_space_qr_finds_the_rank_and_the_nnls_its_optimum():
    """A (6, 9) matrix of rank 4 (two rows repeated): rank 4, ``B[:, perm] = Q R``; NNLS on
    random problems: scipy's optimum value, mu >= 0."""
    from scipy.optimize import nnls as scipy_nnls

    from locoman.hqp.linalg_core import apply_right, nnls, row_space_qr

    rng = np.random.default_rng(0)
    M = rng.standard_normal((6, 9))
    M[4], M[5] = 2.0 * M[0], M[1] - M[2]
    work, tau, perm = M.copy(), np.zeros(6), np.zeros(6, dtype=np.int64)
    rank = row_space_qr(work, 0, 6, 0, 9, tau, perm, 1e-10)
    assert rank == 4
    Q = np.eye(9)
    apply_right(Q, 0, 9, work, 0, 0, 9, tau, rank)  # Q = H_0 ... H_3
    R = np.array([[work[c, j] if j <= c else 0.0 for c in range(6)] for j in range(rank)])
    np.testing.assert_allclose(Q[:, :rank] @ R, M[perm].T, atol=1e-12)
    for seed in range(20):
        rng = np.random.default_rng(seed)
        C, f = rng.standard_normal((8, 5)), rng.standard_normal(8)
        mu = nnls(C, f, 30)
        ref, _ = scipy_nnls(C, f)
        assert np.all(mu >= 0.0)
        assert np.linalg.norm(C @ mu - f) <= np.linalg.norm(C @ ref - f) + 1e-12
