"""Hand-computed hierarchies: the answer of each level is known in closed form."""

import numpy as np
import pytest

from locoman.hqp import BACKENDS, HqpSolution, Level, solve

INF = np.inf


def _eq(A, b, name=""):
    return Level.equality(np.atleast_2d(np.asarray(A, float)), np.atleast_1d(b), name=name)


def _ineq(A, lower=None, upper=None, name=""):
    return Level.inequality(np.atleast_2d(np.asarray(A, float)), lower, upper, name=name)


# (levels, lb, ub, x, violations); x is the minimum-norm lexicographic optimum
CASES = {
    "contradicting inequalities meet halfway, and stay fixed": (
        [_ineq([[1.0], [1.0]], [1.0, -INF], [INF, -1.0]), _eq([1.0], 5.0)],
        None,
        None,
        [0.0],
        [2.0, 25.0],
    ),
    "a satisfiable row of an infeasible inequality level stays hard": (
        [
            _ineq([[1.0, 0.0], [1.0, 0.0], [0.0, 1.0]], [1.0, -INF, -INF], [INF, 0.0, 3.0]),
            _eq([0.0, 1.0], 5.0),
        ],
        None,
        None,
        [0.5, 3.0],
        [0.5, 4.0],
    ),
    "redundant consistent rows, then the freedom left": (
        [_eq([[1.0, 1.0], [2.0, 2.0]], [2.0, 4.0]), _eq([1.0, -1.0], 0.0)],
        None,
        None,
        [1.0, 1.0],
        [0.0, 0.0],
    ),
    "redundant inconsistent rows: least squares along the line": (
        [_eq([[1.0, 1.0], [2.0, 2.0]], [2.0, 2.0]), _eq([1.0, -1.0], 1.0)],
        None,
        None,
        [1.1, 0.1],
        [0.8, 0.0],
    ),
    "a level with no freedom left is only evaluated": (
        [_eq([1.0, 0.0], 1.0), _eq([1.0, 0.0], 3.0), _eq([0.0, 1.0], 7.0)],
        None,
        None,
        [1.0, 7.0],
        [0.0, 4.0, 0.0],
    ),
    "bounds that exclude 0 and the minimum norm": (
        [_eq([1.0, -1.0], 0.5)],
        [1.0, 1.0],
        [5.0, 5.0],
        [1.5, 1.0],
        [0.0],
    ),
    "an inequality above a conflicting equality pair": (
        [_ineq([1.0, 1.0], upper=1.0), _eq(np.eye(2), [1.0, 1.0])],
        None,
        None,
        [0.5, 0.5],
        [0.0, 0.5],
    ),
    "a pinned row inside an inequality level": (
        [_ineq([[1.0, 0.0], [0.0, 1.0]], [1.0, 2.0], [1.0, INF]), _eq(np.eye(2), [0.0, 0.0])],
        None,
        None,
        [1.0, 2.0],
        [0.0, 5.0],
    ),
    "free rows change nothing": (
        [_ineq([[1.0, 1.0]], [-INF], [INF]), _eq([1.0, 0.0], 3.0)],
        None,
        None,
        [3.0, 0.0],
        [0.0, 0.0],
    ),
    "a variable fixed by its bounds": (
        [_eq([1.0, 1.0], 2.0)],
        [0.5, -10.0],
        [0.5, 10.0],
        [0.5, 1.5],
        [0.0],
    ),
    "bounds make a level infeasible, and freeze what it used": (
        [_eq([1.0, 1.0, 0.0], 3.0), _eq([[1.0, -1.0, 0.0], [0.0, 0.0, 1.0]], [1.0, 0.5])],
        [-1.0, -1.0, -1.0],
        [1.0, 1.0, 1.0],
        [1.0, 1.0, 0.5],
        [1.0, 1.0],
    ),
    "the minimum-norm step under a bound": (
        [_ineq([1.0, 1.0], lower=2.0)],
        [-10.0, -10.0],
        [10.0, 0.5],
        [1.5, 0.5],
        [0.0],
    ),
    "empty levels anywhere": (
        [
            Level.equality(np.zeros((0, 2)), np.zeros(0)),
            _eq([1.0, 2.0], 5.0),
            Level.inequality(np.zeros((0, 2))),
        ],
        None,
        None,
        [1.0, 2.0],
        [0.0, 0.0, 0.0],
    ),
}


@pytest.mark.parametrize("case", CASES)
def test_cascade_finds_the_known_answer(case):
    levels, lb, ub, x, violations = CASES[case]
    sol = solve(levels, lb, ub, backend="cascade")
    assert sol.status == "optimal"
    np.testing.assert_allclose(sol.x, x, atol=1e-8)
    np.testing.assert_allclose(sol.level_violations, violations, atol=1e-8)


@pytest.mark.parametrize("case", CASES)
@pytest.mark.parametrize("backend", sorted(set(BACKENDS) - {"cascade"}))
def test_other_backends_are_right_when_they_say_optimal(case, backend):
    levels, lb, ub, _, violations = CASES[case]
    sol = solve(levels, lb, ub, backend=backend)
    if sol.status == "optimal":
        np.testing.assert_allclose(sol.level_violations, violations, atol=1e-6)


def test_only_bounds_give_the_minimum_norm_point_of_the_box():
    sol = solve([], lb=[1.0, -2.0], ub=[3.0, -1.0])
    np.testing.assert_allclose(sol.x, [1.0, -1.0])
    assert sol.level_violations == []


def test_the_solution_reports_what_each_level_did():
    levels = [_eq([1.0, 0.0], 1.0, "a"), _eq([1.0, 0.0], 3.0, "b"), _eq([0.0, 1.0], 7.0, "c")]
    sol = solve(levels)
    assert isinstance(sol, HqpSolution)
    assert sol.backend == "cascade" and sol.optimal
    assert [(i.name, i.kind, i.rows, i.rank) for i in sol.levels] == [
        ("a", "equality", 1, 1),
        ("b", "equality", 1, 0),
        ("c", "equality", 1, 1),
    ]
    assert [i.violation for i in sol.levels] == sol.level_violations
    assert sol.freedom == 0
    assert sol.time_ms > 0 and sum(i.time_ms for i in sol.levels) <= sol.time_ms
    assert repr(sol).startswith("HqpSolution(status='optimal', backend='cascade', n=2,")


def test_auto_is_the_cascade():
    assert solve([_eq([1.0], 2.0)], backend="auto").backend == "cascade"


def test_daqp_certifies_a_feasible_hierarchy_only():
    feasible = [_ineq([1.0, 1.0], upper=1.0), _eq([1.0, -1.0], 0.2)]
    sol = solve(feasible, backend="daqp")
    assert sol.status == "optimal" and sol.backend == "daqp"
    np.testing.assert_allclose(sol.level_violations, [0.0, 0.0], atol=1e-10)
    # x <= 1 above x = 2: DAQP's answer is right, but nothing proves it
    sol = solve([_ineq([1.0], upper=1.0), _eq([1.0], 2.0)], backend="daqp")
    assert sol.status == "uncertified"
    np.testing.assert_allclose(sol.level_violations, [0.0, 1.0], atol=1e-6)
