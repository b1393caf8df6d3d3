"""The cascade reproduces its recorded answers (`reference_cascade.py`): the bench's random
hierarchies, ``test_random.py``'s draws, whole-body ones and a plan's HQPs. Its answer is the
unique minimum-norm lexicographic optimum, so a faster cascade must give the same ``x``."""

import numpy as np
import pytest

from locoman.hqp import solve

from .reference_cascade import load

RECORDED = load()
X_TOL = 1e-9  # |x - x_ref| <= X_TOL * max(1, |x_ref|_inf)


def _violation_bound(A, v_ref, dx):
    """The most a level's violation (a squared distance of ``A x`` to its box) moves when x
    moves by at most ``dx`` in the infinity norm: ``|A dx| <= e = ||A||_inf dx`` moves the
    distance by at most e, so the violation by at most ``2 sqrt(v_ref) e + e^2``."""
    e = float(np.abs(A).sum(axis=1).max(initial=0.0)) * dx
    return 2.0 * np.sqrt(v_ref) * e + e * e


@pytest.mark.parametrize("name, problem, x_ref, v_ref", RECORDED, ids=[r[0] for r in RECORDED])
def test_the_cascade_gives_its_recorded_answer(name, problem, x_ref, v_ref):
    levels, lb, ub = problem
    sol = solve(levels, lb, ub, backend="cascade")
    scale = max(1.0, float(np.abs(x_ref).max()))
    assert float(np.abs(sol.x - x_ref).max()) <= X_TOL * scale, name
    for level, v, ref in zip(levels, sol.level_violations, v_ref, strict=True):
        assert abs(v - ref) <= _violation_bound(level.A, ref, X_TOL * scale) + 1e-12, level
