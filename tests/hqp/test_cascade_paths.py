"""Both ways of a constrained level give the recorded answers: the compiled active set run
to the end from x (``COLD_WORK`` infinite) and DAQP after its first iteration (``COLD_WORK``
0: a bounded least squares polished from DAQP's proposal, an inequality level's slack QP by
DAQP). `cascade_state` stops the compiled one after ``COLD_WORK`` multiply-adds (a speed
choice)."""

import numpy as np
import pytest

from locoman.hqp import cascade_state, solve

from .test_cascade_reference import RECORDED, X_TOL


@pytest.mark.parametrize("cold_work", [0.0, np.inf])
def test_either_path_gives_the_recorded_answers(monkeypatch, cold_work):
    monkeypatch.setattr(cascade_state, "COLD_WORK", cold_work)
    for name, (levels, lb, ub), x_ref, _ in RECORDED:
        x = solve(levels, lb, ub, backend="cascade").x
        scale = max(1.0, float(np.abs(x_ref).max()))
        assert float(np.abs(x - x_ref).max()) <= X_TOL * scale, name
