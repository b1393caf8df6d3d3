"""Random and whole-body hierarchies against the independent brute-force reference."""

import numpy as np
import pytest

from locoman.errors import HqpError
from locoman.hqp import BACKENDS, solve
from locoman.hqp.problems import random_hierarchy, whole_body_hierarchy

from .reference import reference_solve

TOL = 1e-6  # |v - v_ref| <= TOL * max(1, v_ref) on every level


def _draw(seed):
    """n in [5, 80], 2 to 8 levels, bounds half of the time (seeded)."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(5, 81))
    n_levels = int(rng.integers(2, 9))
    return random_hierarchy(rng, n, n_levels, bounds=bool(rng.random() < 0.5))


def _check(levels, lb, ub, backends):
    """Every backend that reports optimal agrees with the reference; the default one must."""
    n = levels[0].n_cols
    ref = reference_solve([(lv.A, lv.lower, lv.upper) for lv in levels], n, lb, ub)
    for backend in backends:
        try:
            sol = solve(levels, lb, ub, backend=backend)
        except HqpError:
            assert backend != "auto", "the default backend must solve every case"
            continue
        if sol.status != "optimal":
            assert backend != "auto", f"the default backend returned {sol.status}"
            continue
        for i, (v, v_ref) in enumerate(zip(sol.level_violations, ref.optima, strict=True)):
            assert abs(v - v_ref) <= TOL * max(1.0, v_ref), (backend, i, levels[i], v, v_ref)
        if lb is not None:  # bounds are hard
            assert np.all(sol.x >= lb - 1e-9) and np.all(sol.x <= ub + 1e-9), backend
        np.testing.assert_allclose(
            sol.level_violations, [lv.violation(sol.x) for lv in levels], rtol=1e-9, atol=1e-12
        )


SEEDS = list(range(60))


@pytest.mark.parametrize("seed", SEEDS)
def test_random_hierarchies_agree_with_the_reference(seed):
    levels, lb, ub = _draw(seed)
    _check(levels, lb, ub, ["auto", *BACKENDS])


@pytest.mark.parametrize("seed", range(3))
@pytest.mark.parametrize("reach", [1.0, 20.0])
def test_whole_body_hierarchies_agree_with_the_reference(seed, reach):
    levels, lb, ub = whole_body_hierarchy(np.random.default_rng(seed), reach=reach)
    _check(levels, lb, ub, ["auto", *BACKENDS])


def test_the_generator_draws_the_pathologies():
    """The sweep holds what it claims: infeasible, rank-deficient and empty levels, and both."""
    kinds, infeasible, deficient, bounded = set(), 0, 0, 0
    for seed in SEEDS:
        levels, lb, ub = _draw(seed)
        bounded += lb is not None
        for lv in levels:
            kinds.add(lv.kind)
            if lv.n_rows >= 2:
                deficient += np.linalg.matrix_rank(lv.A) < lv.n_rows
        infeasible += sum(v > 1e-6 for v in solve(levels, lb, ub).level_violations)
    assert kinds == {"equality", "inequality", "empty"}
    assert infeasible > 20 and deficient > 10 and 10 < bounded < len(SEEDS) - 10


@pytest.mark.parametrize("seed", [1, 4, 7])
def test_warm_start_gives_the_same_answer(seed):
    levels, _, _ = _draw(seed)
    n = levels[0].n_cols
    lb, ub = -0.3 * np.ones(n), 0.3 * np.ones(n)  # tight: the QPs and active sets are used
    cold = solve(levels, lb, ub)
    assert any(info.qp for info in cold.levels)
    rng = np.random.default_rng(seed)
    for start in (cold, cold.x, cold.x + 0.05 * rng.standard_normal(n), np.zeros(n)):
        warm = solve(levels, lb, ub, x0=start)
        np.testing.assert_allclose(warm.level_violations, cold.level_violations, atol=1e-9)
        np.testing.assert_allclose(warm.x, cold.x, atol=1e-7)


def test_daqp_flags_its_wrong_answers():
    """DAQP's hierarchical mode misses the lexicographic optimum here; it must not say optimal."""
    levels, lb, ub = _draw(4)
    cascade, native = solve(levels, lb, ub), solve(levels, lb, ub, backend="daqp")
    gaps = [
        abs(v - c) / max(1.0, c)
        for v, c in zip(native.level_violations, cascade.level_violations, strict=True)
    ]
    assert max(gaps) > 0.1
    assert native.status == "uncertified" and not native.optimal
