"""The hierarchical QP against hand-computed answers and an independent brute-force reference."""

import numpy as np
import pytest

from locoman.errors import HqpError, InvalidProblem, UnknownChoice
from locoman.hqp import BACKENDS, Level, solve

from .reference import reference_solve


def _eq(A, b, name=""):
    return Level.equality(np.atleast_2d(np.asarray(A, float)), np.atleast_1d(b), name=name)


# -- hand-computed hierarchies --------------------------------------------------------------
@pytest.mark.parametrize("backend", ["auto", "cascade"])
def test_inequality_above_a_conflicting_equality(backend):
    """x <= 1 above x = 2: the equality is met as well as the inequality allows."""
    sol = solve([Level([[1.0]], -np.inf, 1.0), _eq([1.0], 2.0)], backend=backend)
    np.testing.assert_allclose(sol.x, [1.0], atol=1e-9)
    np.testing.assert_allclose(sol.level_violations, [0.0, 1.0], atol=1e-9)
    assert sol.status == "optimal"


@pytest.mark.parametrize("backend", ["auto", "cascade"])
def test_contradicting_rows_meet_in_the_middle(backend):
    """x = 1 and x = 2 in one level: least squares gives 1.5, violation 0.25 + 0.25."""
    sol = solve([_eq([[1.0], [1.0]], [1.0, 2.0])], backend=backend)
    np.testing.assert_allclose(sol.x, [1.5], atol=1e-9)
    np.testing.assert_allclose(sol.level_violations, [0.5], atol=1e-9)


@pytest.mark.parametrize("backend", ["auto", "cascade"])
def test_bounds_are_hard_at_every_level(backend):
    sol = solve(
        [_eq([1.0, 0.0], 5.0), _eq([0.0, 1.0], -1.0)], lb=[-2, -2], ub=[2, 2], backend=backend
    )
    np.testing.assert_allclose(sol.x, [2.0, -1.0], atol=1e-9)
    np.testing.assert_allclose(sol.level_violations, [9.0, 0.0], atol=1e-9)


@pytest.mark.parametrize("backend", ["auto", "cascade"])
def test_projection_onto_a_higher_inequality(backend):
    """x0 + x1 <= 1 above (x0, x1) = (2, 1): the projection (1, 0); x2 = 5 is independent."""
    levels = [
        Level([[1.0, 1.0, 0.0]], -np.inf, 1.0),
        _eq(np.eye(3)[:2], [2.0, 1.0]),
        _eq(np.eye(3)[2:], [5.0]),
    ]
    sol = solve(levels, backend=backend)
    np.testing.assert_allclose(sol.x, [1.0, 0.0, 5.0], atol=1e-9)
    np.testing.assert_allclose(sol.level_violations, [0.0, 2.0, 0.0], atol=1e-9)


@pytest.mark.parametrize("backend", ["auto", "cascade"])
def test_minimum_norm_among_optima_and_empty_levels(backend):
    """x0 + x1 = 2 leaves a line of optima: the minimum-norm one is (1, 1)."""
    empty = Level(np.zeros((0, 2)), np.zeros(0), np.zeros(0), name="empty")
    sol = solve([empty, _eq([1.0, 1.0], 2.0), empty], backend=backend)
    np.testing.assert_allclose(sol.x, [1.0, 1.0], atol=1e-9)
    assert sol.level_violations == pytest.approx([0.0, 0.0, 0.0], abs=1e-12)


@pytest.mark.parametrize("backend", ["auto", "cascade"])
def test_lower_inequality_uses_only_the_freedom_left(backend):
    """x0 = 1 first; then 2 <= x0 + x1 <= 3 is met by x1 in [1, 2]; min-norm gives x1 = 1."""
    sol = solve([_eq([1.0, 0.0], 1.0), Level([[1.0, 1.0]], 2.0, 3.0)], backend=backend)
    np.testing.assert_allclose(sol.x, [1.0, 1.0], atol=1e-9)


# -- random hierarchies against the brute-force reference ------------------------------------
def random_hierarchy(rng, n, n_levels):
    """Equality and inequality levels with redundant, contradicting and empty levels."""
    levels = []
    for i in range(n_levels):
        m = (
            int(rng.integers(0, max(2, n // 2)))
            if i % 4 == 3
            else int(rng.integers(1, max(2, n // 2)))
        )
        A = rng.standard_normal((m, n))
        if m > 2 and rng.random() < 0.4:  # redundant row: rank deficiency
            A[-1] = 2.0 * A[0] - A[1]
        if rng.random() < 0.5:
            b = rng.standard_normal(m)
            lower, upper = b.copy(), b.copy()
        else:
            c = rng.standard_normal(m)
            lower, upper = c - rng.uniform(0, 1, m), c + rng.uniform(0, 1, m)
            if m and rng.random() < 0.4:
                lower[-1] = -np.inf
            if m > 1 and rng.random() < 0.3:
                upper[0] = np.inf
        if m > 2 and rng.random() < 0.3:  # two contradicting equality rows
            A[1] = A[0]
            lower[0] = upper[0] = 0.5
            lower[1] = upper[1] = 1.5
        levels.append(Level(A, lower, upper, name=f"L{i}"))
    return levels


CASES = [
    (seed, n, k)
    for seed, (n, k) in enumerate(
        [
            (5, 2),
            (8, 3),
            (12, 4),
            (20, 5),
            (30, 6),
            (40, 8),
            (60, 5),
            (80, 4),
            (25, 8),
            (15, 6),
            (50, 3),
            (10, 8),
            (35, 5),
            (70, 6),
            (6, 5),
            (45, 7),
        ]
    )
]


@pytest.mark.parametrize(("seed", "n", "n_levels"), CASES)
@pytest.mark.parametrize("bounded", [False, True])
def test_random_hierarchies_agree_with_the_reference(seed, n, n_levels, bounded):
    rng = np.random.default_rng(1000 + seed)
    levels = random_hierarchy(rng, n, n_levels)
    lb = ub = None
    if bounded:
        lb, ub = -rng.uniform(0.3, 2.0, n), rng.uniform(0.3, 2.0, n)
    ref = reference_solve([(L.A, L.lower, L.upper) for L in levels], n, lb, ub)
    for backend in ["auto", *BACKENDS]:
        try:
            sol = solve(levels, lb, ub, backend=backend)
        except HqpError:
            assert backend != "auto", "the default backend must solve every case"
            continue
        if sol.status != "optimal":
            assert backend != "auto", f"default backend returned {sol.status}"
            continue
        assert len(sol.level_violations) == n_levels
        for i, (v, v_ref) in enumerate(zip(sol.level_violations, ref.optima, strict=True)):
            assert abs(v - v_ref) <= 1e-6 * max(1.0, v_ref), (backend, i, v, v_ref)
        if lb is not None:
            assert np.all(sol.x >= lb - 1e-9) and np.all(sol.x <= ub + 1e-9)
        # the reported violations are those of the returned x
        for L, v in zip(levels, sol.level_violations, strict=True):
            r = L.A @ sol.x
            w = np.maximum(L.lower - r, 0) + np.maximum(r - L.upper, 0)
            assert v == pytest.approx(float(w @ w), rel=1e-9, abs=1e-12)


@pytest.mark.parametrize("seed", range(6))
def test_warm_start_gives_the_same_answer(seed):
    rng = np.random.default_rng(seed)
    n = 30
    levels = random_hierarchy(rng, n, 6)
    lb, ub = -np.ones(n), np.ones(n)
    cold = solve(levels, lb, ub)
    for start in (cold, cold.x + 0.1 * rng.standard_normal(n), np.zeros(n)):
        warm = solve(levels, lb, ub, x0=start)
        np.testing.assert_allclose(
            warm.level_violations, cold.level_violations, rtol=1e-6, atol=1e-9
        )
        np.testing.assert_allclose(warm.x, cold.x, atol=1e-6)


# -- bad input: the exact messages -----------------------------------------------------------
EYE = np.eye(2)


@pytest.mark.parametrize(
    ("call", "message", "level", "row"),
    [
        (
            lambda: solve([Level(np.ones((2, 3)), 0, 0), Level(np.ones((1, 4)), 0, 0)]),
            "level 1: A has 4 columns, expected n = 3",
            1,
            None,
        ),
        (
            lambda: solve([Level([[1.0, np.nan]], 0, 0)]),
            "level 0, row 0: A[0, 1] is nan (A must be finite)",
            0,
            0,
        ),
        (
            lambda: solve([_eq([1.0, 0.0], 0.0), Level([[1.0, np.inf]], 0, 0)]),
            "level 1, row 0: A[0, 1] is inf (A must be finite)",
            1,
            0,
        ),
        (
            lambda: solve([Level(EYE, [0, 2], [1, 1])]),
            "level 0, row 1: lower > upper (2 > 1)",
            0,
            1,
        ),
        (
            lambda: solve([Level(EYE, [0, np.inf], [1, np.inf])]),
            "level 0, row 1: lower is +inf (only -inf is allowed)",
            0,
            1,
        ),
        (
            lambda: solve([Level(EYE, [0, -np.inf], [1, -np.inf])]),
            "level 0, row 1: upper is -inf (only +inf is allowed)",
            0,
            1,
        ),
        (
            lambda: solve([Level(EYE, [0, 0, 0], [1, 1])]),
            "level 0: lower has shape (3,), expected (2,) for 2 rows of A",
            0,
            None,
        ),
        (
            lambda: solve([Level(EYE, 0, 0)], lb=[0, 1], ub=[1, 0]),
            "bounds contradict at index 1: lb > ub (1 > 0)",
            None,
            1,
        ),
        (
            lambda: solve([Level(EYE, 0, 0)], lb=[0, 1, 2]),
            "lb has shape (3,), expected (2,)",
            None,
            None,
        ),
        (
            lambda: solve([Level(EYE, 0, 0)], x0=[np.nan, 0]),
            "x0[0] is nan (x0 must be finite)",
            None,
            0,
        ),
    ],
)
def test_bad_input_names_the_level_and_row(call, message, level, row):
    with pytest.raises(InvalidProblem) as info:
        call()
    assert str(info.value) == message
    assert (info.value.level, info.value.row) == (level, row)


def test_unknown_backend_lists_the_valid_ones():
    with pytest.raises(UnknownChoice) as info:
        solve([Level(EYE, 0, 0)], backend="magic")
    assert str(info.value) == "unknown backend 'magic'; valid: auto, cascade, daqp"
