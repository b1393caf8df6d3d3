"""A stacked system of general levels (`solve_rows`, `stacked_levels`: a planner's iteration):
DAQP's answer bitwise the one of the levels built one by one and passed to `solve`, and the
same errors on bad input."""

import numpy as np
import pytest

from locoman.errors import InvalidProblem
from locoman.hqp import Level, solve, solve_rows
from locoman.hqp.level import stacked_levels

SIZES = [6, 5, 9, 3]
NAMES = ["trust", "com", "collision", "hand"]


def _stack(seed, n=14):
    """Random rows: two-sided, one-sided and equality rows mixed, tight bounds."""
    rng = np.random.default_rng(seed)
    m = sum(SIZES)
    A = rng.standard_normal((m, n))
    lower = -rng.uniform(0.0, 0.5, m)
    upper = rng.uniform(0.0, 0.5, m)
    upper[6:11] = np.inf  # one-sided rows
    lower[20:] = upper[20:] = rng.standard_normal(3)  # the hand: equalities
    lower[2] = upper[2]  # an equality among inequalities
    half = rng.uniform(0.1, 1.0, n)
    return A, lower, upper, -half, half


def _levels(A, lower, upper):
    ends = np.cumsum(SIZES)
    spans = zip(NAMES, [0, *ends[:-1]], ends, strict=True)
    return [Level(A[i:j], lower[i:j], upper[i:j], name=name) for name, i, j in spans]


@pytest.mark.parametrize("backend", ["daqp", "cascade"])
@pytest.mark.parametrize("seed", range(8))
def test_the_stacked_rows_give_the_answer_of_their_levels(backend, seed):
    A, lower, upper, lb, ub = _stack(seed)
    stacked = solve_rows(A, lower, upper, SIZES, NAMES, lb, ub, backend=backend)
    one_by_one = solve(_levels(A, lower, upper), lb, ub, backend=backend)
    np.testing.assert_array_equal(stacked.x, one_by_one.x)
    assert stacked.level_violations == one_by_one.level_violations
    assert stacked.status == one_by_one.status
    assert [(i.name, i.kind, i.rows) for i in stacked.levels] == [
        (i.name, i.kind, i.rows) for i in one_by_one.levels
    ]
    kinds = ["inequality", "inequality", "inequality", "equality"]
    assert [i.kind for i in stacked.levels] == kinds


def test_stacked_levels_are_views_of_the_rows():
    A, lower, upper, _, _ = _stack(0)
    levels = stacked_levels(A, lower, upper, SIZES, NAMES)
    assert [lv.n_rows for lv in levels] == SIZES
    assert all(np.shares_memory(lv.A, A) for lv in levels)


def _with(array, index, value):
    out = np.array(array, dtype=float)
    out[index] = value
    return out


A0, LO0, UP0, LB0, UB0 = _stack(1)


@pytest.mark.parametrize(
    "args",
    [
        (_with(A0, (8, 3), np.nan), LO0, UP0, LB0, UB0),
        (A0, _with(LO0, 12, np.inf), UP0, LB0, UB0),
        (A0, LO0, _with(UP0, 4, -np.inf), LB0, UB0),
        (A0, _with(LO0, 13, 2.0), UP0, LB0, UB0),
        (A0, LO0, UP0, _with(LB0, 3, np.nan), UB0),
        (A0, LO0, UP0, LB0, _with(UB0, 5, -2.0)),
    ],
)
def test_bad_rows_get_the_errors_of_solve(args):
    A, lower, upper, lb, ub = args
    with pytest.raises(InvalidProblem) as stacked:
        solve_rows(A, lower, upper, SIZES, NAMES, lb, ub, backend="daqp")
    with pytest.raises(InvalidProblem) as one_by_one:
        solve(_levels(A, lower, upper), lb, ub, backend="daqp")
    assert str(stacked.value) == str(one_by_one.value)


def test_sizes_that_do_not_add_up_are_named():
    with pytest.raises(InvalidProblem, match="level sizes add up to 22, A has 23 rows"):
        solve_rows(A0, LO0, UP0, [6, 5, 8, 3], NAMES, LB0, UB0, backend="daqp")
