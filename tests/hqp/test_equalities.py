"""A stacked system of equality levels (`solve_equalities`, `equality_levels`): the same answer
and the same errors as the levels built one by one and passed to `solve`."""

import numpy as np
import pytest

from locoman.errors import InvalidProblem, UnknownChoice
from locoman.hqp import Level, solve
from locoman.hqp.backends import solve_equalities
from locoman.hqp.level import equality_levels

SIZES = [4, 3, 2, 6]
NAMES = ["feet", "waist", "hand", "posture"]


def _stack(seed, n=12):
    """Random stacked rows (15, n), one level contradicting the ones above, tight bounds."""
    rng = np.random.default_rng(seed)
    A = rng.standard_normal((sum(SIZES), n))
    A[7:9] = A[0:2] + 1e-3 * rng.standard_normal((2, n))  # the hand fights the feet
    b = rng.standard_normal(sum(SIZES))
    half = rng.uniform(0.2, 1.0, n)
    lb, ub = -half, half
    lb[:2], ub[:2] = -np.inf, np.inf  # free variables, like a free flyer
    return A, b, lb, ub


def _levels(A, b):
    ends = np.cumsum(SIZES)
    return [
        Level.equality(A[i:j], b[i:j], name=name)
        for name, i, j in zip(NAMES, [0, *ends[:-1]], ends, strict=True)
    ]


@pytest.mark.parametrize("backend", ["daqp", "cascade", "auto"])
@pytest.mark.parametrize("seed", range(6))
def test_the_stacked_system_gives_the_answer_of_its_levels(backend, seed):
    A, b, lb, ub = _stack(seed)
    stacked = solve_equalities(A, b, SIZES, NAMES, lb, ub, backend=backend)
    one_by_one = solve(_levels(A, b), lb, ub, backend=backend)
    np.testing.assert_allclose(stacked.x, one_by_one.x, rtol=0, atol=1e-12)
    np.testing.assert_allclose(
        stacked.level_violations, one_by_one.level_violations, rtol=1e-12, atol=1e-15
    )
    assert stacked.status == one_by_one.status
    assert stacked.backend == one_by_one.backend
    assert [(i.name, i.kind, i.rows) for i in stacked.levels] == [
        (name, "equality", m) for name, m in zip(NAMES, SIZES, strict=True)
    ]
    levels = _levels(A, b)
    np.testing.assert_allclose(
        stacked.level_violations, [lv.violation(stacked.x) for lv in levels], rtol=1e-9, atol=1e-12
    )


def test_daqp_flags_a_stack_it_cannot_meet():
    """The hand contradicts the feet: DAQP's point is returned, marked uncertified."""
    A, b, lb, ub = _stack(0)
    sol = solve_equalities(A, b, SIZES, NAMES, lb, ub, backend="daqp")
    assert sol.status == "uncertified"
    assert sol.level_violations[2] > 1e-6


def test_a_feasible_stack_is_certified():
    rng = np.random.default_rng(3)
    A = rng.standard_normal((sum(SIZES), 20))
    b = A @ rng.uniform(-0.1, 0.1, 20)
    sol = solve_equalities(A, b, SIZES, NAMES, -np.ones(20), np.ones(20), backend="daqp")
    assert sol.status == "optimal"
    np.testing.assert_allclose(sol.level_violations, 0.0, atol=1e-12)


def _with(array, index, value):
    out = np.array(array, dtype=float)
    out[index] = value
    return out


A0, B0, LB0, UB0 = _stack(1)


@pytest.mark.parametrize(
    ("A", "b", "lb", "ub", "message"),
    [
        (
            _with(A0, (5, 3), np.nan),
            B0,
            LB0,
            UB0,
            "level 1 ('waist'), row 1: A[1, 3] is nan (A must be finite)",
        ),
        (
            _with(A0, (9, 0), np.inf),
            B0,
            LB0,
            UB0,
            "level 3 ('posture'), row 0: A[0, 0] is inf (A must be finite)",
        ),
        (A0, _with(B0, 8, np.nan), LB0, UB0, "level 2 ('hand'), row 1: lower is nan"),
        (
            A0,
            _with(B0, 0, np.inf),
            LB0,
            UB0,
            "level 0 ('feet'), row 0: lower is +inf (only -inf is allowed)",
        ),
        (A0, B0, _with(LB0, 4, 2.0), UB0, "bounds contradict at index 4: lb > ub (2 > "),
        (
            A0,
            B0,
            LB0,
            _with(UB0, 5, np.nan),
            "ub[5] is nan (only finite values and +inf are allowed)",
        ),
        (
            A0,
            B0,
            _with(LB0, 3, np.inf),
            UB0,
            "lb[3] is +inf (only finite values and -inf are allowed)",
        ),
        (
            A0,
            B0,
            LB0,
            _with(UB0, 2, -np.inf),
            "ub[2] is -inf (only finite values and +inf are allowed)",
        ),
        (A0, B0, LB0[:-1], UB0, "lb has shape (11,), expected (12,)"),
    ],
)
@pytest.mark.parametrize("backend", ["daqp", "cascade"])
def test_bad_input_raises_what_solve_raises(A, b, lb, ub, message, backend):
    with pytest.raises(InvalidProblem) as stacked:
        solve_equalities(A, b, SIZES, NAMES, lb, ub, backend=backend)
    with pytest.raises(InvalidProblem) as one_by_one:
        solve(_levels(A, b), lb, ub, backend=backend)
    assert str(stacked.value) == str(one_by_one.value)
    assert str(stacked.value).startswith(message)


def test_sizes_that_do_not_add_up_are_refused():
    with pytest.raises(InvalidProblem) as info:
        solve_equalities(A0, B0, [4, 3], NAMES[:2], LB0, UB0, backend="daqp")
    assert str(info.value) == (
        "a stacked system of 7 rows needs A (m, n) and b (m,) with m = 7, "
        "got shapes (15, 12) and (15,)"
    )


def test_an_unknown_backend_is_refused():
    with pytest.raises(UnknownChoice):
        solve_equalities(A0, B0, SIZES, NAMES, LB0, UB0, backend="magic")


def test_equality_levels_are_views_of_the_stack():
    levels = equality_levels(A0, B0, SIZES, NAMES)
    for level, reference in zip(levels, _levels(A0, B0), strict=True):
        assert level.name == reference.name and level.kind == reference.kind == "equality"
        assert np.shares_memory(level.A, A0) and np.shares_memory(level.lower, B0)
        np.testing.assert_array_equal(level.A, reference.A)
        np.testing.assert_array_equal(level.lower, reference.lower)
        np.testing.assert_array_equal(level.upper, reference.upper)
        np.testing.assert_array_equal(level.pinned, reference.pinned)
        level.check(0, A0.shape[1])  # well formed


def test_an_empty_level_in_the_stack_is_empty():
    levels = equality_levels(A0[:4], B0[:4], [4, 0], ["feet", "none"])
    assert [lv.kind for lv in levels] == ["equality", "empty"]
    sol = solve(levels, LB0, UB0, backend="daqp")
    assert sol.level_violations[1] == 0.0


def test_a_read_only_stack_is_solved_and_left_alone():
    A, b, lb, ub = _stack(2)
    frozen = A.copy()
    frozen.setflags(write=False)
    sol = solve_equalities(frozen, b, SIZES, NAMES, lb, ub, backend="daqp")
    np.testing.assert_array_equal(frozen, A)
    np.testing.assert_allclose(sol.x, solve(_levels(A, b), lb, ub, backend="daqp").x, atol=1e-12)
