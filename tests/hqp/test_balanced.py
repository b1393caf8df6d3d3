"""Levels balanced for DAQP (`daqp_native.balanced`): DAQP's hierarchical mode scales each
row to unit norm, which reweights a level whose rows differ in norm (the controller's posture
level with its weighted momentum rows); the balanced rows are the same least squares."""

import numpy as np

from locoman.hqp.backends import solve_equalities
from locoman.hqp.bounded import daqp_x
from locoman.hqp.daqp_native import balanced, solve_daqp_equalities
from locoman.hqp.linalg_core import equal_row_norms


def test_balanced_rows_have_one_norm_and_the_same_least_squares():
    """Rows of norms 0.1 to 100: one norm, their root mean square; ``A'A``, ``A'b`` and
    ``b'b`` (hence every least squares of the rows) unchanged."""
    rng = np.random.default_rng(3)
    A = rng.standard_normal((7, 12)) * np.logspace(-1, 2, 7)[:, None]
    b = rng.standard_normal(7)
    R, c = A.copy(), b.copy()
    equal_row_norms(R, c, 0, 7)
    norms = np.linalg.norm(R, axis=1)
    np.testing.assert_allclose(norms, np.sqrt(np.mean(np.sum(A * A, axis=1))), rtol=1e-12)
    scale = np.abs(A.T @ A).max()
    np.testing.assert_allclose(R.T @ R, A.T @ A, rtol=0, atol=1e-12 * scale)
    np.testing.assert_allclose(R.T @ c, A.T @ b, rtol=0, atol=1e-12 * scale)
    assert abs(c @ c - b @ b) <= 1e-12 * (b @ b)


def _weighted(seed):
    """A feasible level of 4 rows above a contradicting level of 8 rows (more than the 6
    directions left), two of them weighted 30 times, like the controller's momentum rows."""
    rng = np.random.default_rng(seed)
    n = 10
    A = rng.standard_normal((12, n))
    A[10:] *= 30.0
    b = rng.standard_normal(12)
    lb, ub = np.full(n, -5.0), np.full(n, 5.0)
    return A, b, [4, 8], ["top", "weighted"], lb, ub


def test_daqp_on_balanced_levels_finds_the_weighted_optimum():
    """The cascade's optimum of the weighted level: DAQP on the raw rows leaves it 20 % above
    or more (the reweighting this fixes), on the balanced rows within 1e-4 relative (DAQP is
    not exact: 1e-6 here); the balanced rows are the same least squares."""
    for seed in range(5):
        A, b, sizes, names, lb, ub = _weighted(seed)
        reference = solve_equalities(A, b, sizes, names, lb, ub, backend="cascade")
        best = reference.level_violations[1]
        raw = solve_daqp_equalities(A, b, sizes, names, lb, ub).x
        x = daqp_x(A, b, sizes, names, lb, ub)
        assert np.sum((A[4:] @ raw - b[4:]) ** 2) > 1.2 * best
        assert np.sum((A[4:] @ x - b[4:]) ** 2) <= best * (1.0 + 1e-4)
        B, _ = balanced(A, b, sizes)
        np.testing.assert_allclose(B.T @ B, A.T @ A, rtol=1e-12, atol=1e-9)
