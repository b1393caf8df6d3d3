"""The compiled pieces of the cascade's active set against LAPACK and against a brute-force
optimum: pivoted QR, the application of Q, the min-norm least squares, the active set; the
hard constraints' tolerance bands against their numpy form."""

import numpy as np
import pytest
from scipy.linalg import lapack
from scipy.optimize import minimize

from locoman.hqp import cascade_core as core
from locoman.hqp.cascade_algebra import FEAS_TOL, _margin


def _deficient(rng, m, k, rank):
    """A (m, k) Gaussian matrix of the given rank."""
    return rng.standard_normal((m, rank)) @ rng.standard_normal((rank, k))


def _q(B, tau):
    """Q (k, k) of a QR kept in B, built by applying it to the identity's columns."""
    k = B.shape[0]
    Q = np.eye(k)
    for j in range(k):
        core._apply_q(B, tau, Q[:, j], False)
    return Q


@pytest.mark.parametrize("m, k, rank", [(6, 20, 6), (9, 20, 8), (25, 20, 20), (30, 12, 5)])
def test_pivoted_qr_factors_and_reveals_the_rank_like_lapack(m, k, rank):
    M = _deficient(np.random.default_rng(m + k), m, k, rank)
    B, tau, perm, got = core._factor(M, 1e-10)
    assert got == rank
    Q, R = _q(B, tau), np.triu(B)
    np.testing.assert_allclose(Q.T @ Q, np.eye(k), atol=1e-12)
    np.testing.assert_allclose(Q @ R, M.T[:, perm], atol=1e-11)
    qr, _, _, _, _ = lapack.dgeqp3(M.T)  # the same pivots, up to their sign
    n = min(rank, m, k)
    np.testing.assert_allclose(np.abs(B.diagonal()[:n]), np.abs(qr.diagonal()[:n]), rtol=1e-9)


def test_q_transpose_undoes_q_and_rotate_is_the_product():
    rng = np.random.default_rng(3)
    B, tau, _, _ = core._factor(rng.standard_normal((7, 15)), 1e-10)
    v = rng.standard_normal(15)
    w = v.copy()
    core._apply_q(B, tau, w, False)
    core._apply_q(B, tau, w, True)
    np.testing.assert_allclose(w, v, atol=1e-13)
    X = rng.standard_normal((4, 15))
    XQ = X.copy()
    core._rotate(XQ, B, tau)
    np.testing.assert_allclose(XQ, X @ _q(B, tau), atol=1e-12)


@pytest.mark.parametrize("m, k, rank", [(5, 12, 5), (8, 12, 4), (12, 7, 7)])
def test_coefficients_give_the_min_norm_least_squares(m, k, rank):
    rng = np.random.default_rng(m * k)
    M, r = _deficient(rng, m, k, rank), rng.standard_normal(m)
    B, tau, perm, got = core._factor(M, 1e-10)
    y = np.zeros(k)
    y[:got] = core._coefficients(B, perm, got, r)
    core._apply_q(B, tau, y, False)
    np.testing.assert_allclose(y, np.linalg.pinv(M) @ r, atol=1e-10)


@pytest.mark.parametrize("seed", range(8))
def test_active_set_reaches_the_bounded_least_squares_optimum(seed):
    """``min ||E d - f||`` under box rows ``lo <= C d <= up`` (feasible start d = 0): the
    compiled active set and SLSQP agree on the optimal cost, and the answer is feasible."""
    rng = np.random.default_rng(seed)
    q, k, p = 12, 8, 10
    E, f = rng.standard_normal((q, k)), 3.0 * rng.standard_normal(q)
    C = rng.standard_normal((p, k))
    lo, up = -rng.uniform(0.2, 1.0, p), rng.uniform(0.2, 1.0, p)
    d, status, _ = core.active_set(
        E, f, C, np.zeros(p), lo, up, np.zeros(k), np.zeros(0, np.int64),
        np.zeros(p, np.bool_), 100, 1e-9, 1e-10,
    )  # fmt: skip
    assert status == core.OPTIMAL
    assert np.all(C @ d >= lo - 1e-9) and np.all(C @ d <= up + 1e-9)
    cons = [
        {"type": "ineq", "fun": lambda x: C @ x - lo},
        {"type": "ineq", "fun": lambda x: up - C @ x},
    ]
    ref = minimize(lambda x: np.sum((E @ x - f) ** 2), np.zeros(k), constraints=cons,
                   method="SLSQP", options={"ftol": 1e-14, "maxiter": 500})  # fmt: skip
    cost = float(np.sum((E @ d - f) ** 2))
    assert cost <= ref.fun + 1e-7 * max(1.0, ref.fun)
    assert cost >= ref.fun - 1e-6 * max(1.0, ref.fun)  # SLSQP is near the optimum too


def _run(M, rhs, ends, x, lo, up):
    """`meet_run` in the identity basis under the bounds ``lo <= x <= up``."""
    n = x.shape[0]
    tol = 1e-9 * (1.0 + np.abs(lo)), 1e-9 * (1.0 + np.abs(up))
    sides = (lo, up, lo - tol[0], up + tol[1])
    ends = np.asarray(ends, np.int64)
    identity = np.eye(n)  # C and C Z: the bounds, in the identity basis
    return core.meet_run(M, rhs, ends, x, np.zeros((0, 0)), identity, identity, sides, 4, 1e-10)


def test_a_run_meets_its_longest_independent_prefix_at_the_min_norm_point():
    rng = np.random.default_rng(5)
    n = 12
    A = rng.standard_normal((5, n))
    A[4] = A[0] - 2.0 * A[1]  # the second level (rows 3, 4) depends on the first
    rhs = rng.standard_normal(5)
    wide = np.full(n, 1e6)
    met, clamped, x, _, _ = _run(A, rhs, [3, 5], np.zeros(n), -wide, wide)
    assert (met, clamped) == (1, False)
    np.testing.assert_allclose(x, np.linalg.pinv(A[:3]) @ rhs[:3], atol=1e-12)


def test_a_run_whose_step_breaks_a_bound_is_clamped_onto_it():
    rng = np.random.default_rng(6)
    n = 10
    A, rhs = rng.standard_normal((3, n)), 5.0 * rng.standard_normal(3)
    free = np.linalg.pinv(A) @ rhs
    lo, up = np.full(n, -np.inf), np.full(n, np.inf)
    j = int(np.argmax(np.abs(free)))
    lo[j], up[j] = -0.5 * abs(free[j]), 0.5 * abs(free[j])  # the free step breaks this bound
    met, clamped, x, _, _ = _run(A, rhs, [3], np.zeros(n), lo, up)
    assert (met, clamped) == (1, True)
    np.testing.assert_allclose(A @ x, rhs, atol=1e-10)
    assert lo[j] - 1e-9 <= x[j] <= up[j] + 1e-9 and abs(abs(x[j]) - up[j]) < 1e-9


def test_the_active_set_stops_after_its_work_limit():
    """A problem needing several iterations: a limit of 0 multiply-adds stops it after its
    first (FAIL); a limit above what it spends lets it reach the same optimum as no limit."""
    rng = np.random.default_rng(0)
    q, k, p = 12, 8, 10
    E, f = rng.standard_normal((q, k)), 3.0 * rng.standard_normal(q)
    C = rng.standard_normal((p, k))
    lo, up = -rng.uniform(0.2, 1.0, p), rng.uniform(0.2, 1.0, p)
    args = (E, f, C, np.zeros(p), lo, up, np.zeros(k), np.zeros(0, np.int64),
            np.zeros(p, np.bool_), 100, 1e-9, 1e-10)  # fmt: skip
    d, status, iterations = core.active_set(*args)
    assert status == core.OPTIMAL and iterations > 1
    spent = iterations * (k * p * p + q * k * p + p * k)  # at most p working rows
    _, stopped, first = core.active_set(*args, 0.0)
    assert (stopped, first) == (core.FAIL, 1)
    d_limited, status_limited, _ = core.active_set(*args, float(spent))
    assert status_limited == core.OPTIMAL
    np.testing.assert_array_equal(d_limited, d)


def test_appending_a_row_updates_the_qr_and_the_rotated_cost():
    """`_append`: the working rows' QR with one more row is a QR of the stacked rows, and
    ``EQ`` becomes ``E Q`` for the new Q; a dependent row is refused."""
    rng = np.random.default_rng(8)
    k, w, q = 9, 4, 3
    W, a, E = rng.standard_normal((w, k)), rng.standard_normal(k), rng.standard_normal((q, k))
    B, tau, perm, _ = core._factor(W, 1e-10)
    B_all, tau_all, perm_all = np.zeros((k, k)), np.zeros(k), np.zeros(k, np.int64)
    B_all[:, :w], tau_all[:w], perm_all[:w] = B, tau, perm
    EQ = E.copy()
    core._rotate(EQ, B, tau)
    assert core._append(B_all, tau_all, perm_all, w, a, EQ, 1e-10)
    Q, R = _q(B_all[:, : w + 1], tau_all[: w + 1]), np.triu(B_all[:, : w + 1])
    stacked = np.vstack([W[perm], a]).T  # the factored rows in their pivoted order, then a
    np.testing.assert_allclose(Q @ R, stacked, atol=1e-12)
    np.testing.assert_allclose(EQ, E @ Q, atol=1e-12)
    dependent = W[0] - 2.0 * W[1]
    assert not core._append(B_all, tau_all, perm_all, w + 1, dependent, EQ, 1e-10)


@pytest.mark.parametrize("seed", range(5))
def test_the_tolerance_bands_are_the_numpy_ones_bit_for_bit(seed):
    """`tolerance_bands` against ``lo -/+ _margin(lo)``, ``up +/- _margin(up)`` (the form
    `_Hard` computed them in before session 14), infinite sides and their NaN included."""
    rng = np.random.default_rng(seed)
    p = 40
    lo = rng.standard_normal(p) * 10.0 ** rng.uniform(-12, 6, p)
    up = lo + rng.uniform(0.0, 3.0, p)
    lo[rng.random(p) < 0.3] = -np.inf
    up[rng.random(p) < 0.3] = np.inf
    with np.errstate(invalid="ignore"):
        expected = (lo - _margin(lo), up + _margin(up), lo + _margin(lo), up - _margin(up))
    got = core.tolerance_bands(lo, up, FEAS_TOL)
    for g, e in zip(got, expected, strict=True):
        assert np.array_equal(np.isnan(g), np.isnan(e))
        finite = ~np.isnan(e)
        assert g[finite].tobytes() == e[finite].tobytes()
