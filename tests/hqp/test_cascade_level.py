"""An equality level in one compiled call (`locoman.hqp.cascade_level`) on random draws: the
min-norm least squares and the null-space basis it leaves, the bounded least-squares optimum
when the step breaks a bound (against SLSQP), the hand-back to DAQP, and a run that cannot be
met solving its first level alone."""

import numpy as np
import pytest
from scipy.optimize import minimize

from locoman.hqp import cascade_level as kernel
from locoman.hqp.cascade_algebra import _Hard

RANK_TOL, DUAL_TOL = 1e-10, 1e-9


def _level(rng, m, k, rank):
    """A (m, k) Gaussian matrix of the given rank and a right-hand side (m,)."""
    M = rng.standard_normal((m, rank)) @ rng.standard_normal((rank, k))
    return M, 3.0 * rng.standard_normal(m)


def _inputs(Z, lo, up):
    """C, C Z and the sides of `equality_level` for the bounds ``lo <= x <= up``."""
    n = lo.shape[0]
    hard = _Hard(np.eye(n), lo, up, np.arange(n))
    sides = (hard.lo, hard.up, hard.lo_tol, hard.up_tol, hard.lo_act, hard.up_act)
    return hard.C, hard.C @ Z, sides


def _basis(rng, n, k):
    """An orthonormal (n, k) basis, C order."""
    return np.ascontiguousarray(np.linalg.qr(rng.standard_normal((n, k)))[0])


def _solve(M, r, x, Z, lo, up, work_limit=np.inf):
    C, CZ, sides = _inputs(Z, lo, up)
    p, k = C.shape[0], Z.shape[1]
    return kernel.equality_level(
        M, r, x, Z, C, CZ, sides, 2 * p + k + 10, DUAL_TOL, RANK_TOL, work_limit
    )


@pytest.mark.parametrize("seed", range(6))
def test_an_unconstrained_level_takes_the_min_norm_step_and_leaves_its_null_space(seed):
    rng = np.random.default_rng(seed)
    n, k = 14, 11
    m, rank = int(rng.integers(2, 9)), int(rng.integers(1, 7))
    rank = min(rank, m)
    Z, x = _basis(rng, n, k), rng.standard_normal(n)
    M, r = _level(rng, m, k, rank)
    wide = np.full(n, 1e6)
    x_new, Z_new, got, how, _ = _solve(M, r, x, Z, -wide, wide)
    assert (got, how) == (rank, kernel.LEAST_SQUARES)
    np.testing.assert_allclose(x_new, x + Z @ (np.linalg.pinv(M) @ r), atol=1e-10)
    assert Z_new.shape == (n, k - rank)
    np.testing.assert_allclose(Z_new.T @ Z_new, np.eye(k - rank), atol=1e-12)
    np.testing.assert_allclose(Z @ (Z.T @ Z_new), Z_new, atol=1e-12)  # within the freedom left
    np.testing.assert_allclose(M @ (Z.T @ Z_new), 0.0, atol=1e-10)  # in the level's null space


@pytest.mark.parametrize("seed", range(6))
def test_a_step_breaking_a_bound_reaches_the_bounded_least_squares_optimum(seed):
    """A rank-deficient level whose least-squares step breaks bounds: the compiled active set
    from x gives a feasible point whose cost is SLSQP's optimum."""
    rng = np.random.default_rng(10 + seed)
    n, k, m, rank = 10, 10, 7, 5
    Z, x = np.eye(n), np.zeros(n)
    M, r = _level(rng, m, k, rank)
    free = np.linalg.pinv(M) @ r
    half = 0.5 * np.abs(free) + 0.05
    lo, up = -half, half  # x = 0 inside; the free step leaves the box
    x_new, _, got, how, _ = _solve(M, r, x, Z, lo, up)
    assert (got, how) == (rank, kernel.ACTIVE_SET)
    assert np.all(x_new >= lo - 1e-9) and np.all(x_new <= up + 1e-9)
    ref = minimize(lambda v: np.sum((M @ v - r) ** 2), np.zeros(n), method="SLSQP",
                   bounds=list(zip(lo, up, strict=True)),
                   options={"ftol": 1e-14, "maxiter": 500})  # fmt: skip
    cost = float(np.sum((M @ x_new - r) ** 2))
    assert cost <= ref.fun + 1e-7 * max(1.0, ref.fun)


def test_what_it_cannot_finish_it_hands_back_with_the_new_basis():
    """A full-rank level under a broken bound, and an active set out of work: x unchanged,
    `NEEDS_QP`, the basis after the level all the same."""
    rng = np.random.default_rng(21)
    n = 8
    M, r = _level(rng, 8, n, 8)
    lo, up = np.full(n, -0.01), np.full(n, 0.01)
    x = np.zeros(n)
    x_new, Z_new, got, how, _ = _solve(M, r, x, np.eye(n), lo, up)
    assert (got, how, Z_new.shape) == (n, kernel.NEEDS_QP, (n, 0))
    np.testing.assert_array_equal(x_new, x)
    M, r = _level(rng, 6, n, 4)
    x_new, Z_new, got, how, _ = _solve(M, r, x, np.eye(n), lo, up, work_limit=0.0)
    assert (got, how, Z_new.shape) == (4, kernel.NEEDS_QP, (n, 4))
    np.testing.assert_array_equal(x_new, x)


def test_a_run_that_cannot_be_met_solves_its_first_level_alone():
    rng = np.random.default_rng(7)
    n = 12
    first, r1 = _level(rng, 4, n, 3)  # dependent rows: no prefix is met at once
    second, r2 = _level(rng, 2, n, 2)
    M, rhs = np.vstack([first, second]), np.concatenate([r1, r2])
    Z, x, wide = np.eye(n), np.zeros(n), np.full(n, 1e6)
    C, CZ, sides = _inputs(Z, -wide, wide)
    met, x_new, Z_new, rank, how, _, _, _ = kernel.equality_run(
        M, rhs, np.array([4, 6]), x, Z, C, CZ, sides, 4, 2 * n + n + 10, DUAL_TOL, RANK_TOL,
        np.inf,
    )  # fmt: skip
    assert (met, rank, how) == (0, 3, kernel.LEAST_SQUARES)
    np.testing.assert_allclose(x_new, np.linalg.pinv(first) @ r1, atol=1e-10)
    assert Z_new.shape == (n, n - 3)
