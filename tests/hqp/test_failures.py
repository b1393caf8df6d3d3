"""A backend that fails raises HqpError (with what it was given), never returns a wrong answer."""

import numpy as np
import pytest

from locoman.errors import HqpError
from locoman.hqp import Level, cascade_state, daqp_native, solve


def _iteration_limit(*args, **kwargs):
    return np.zeros(1), 0.0, -4, {"iterations": 20_000}


def _no_compiled_slack_qp(*args):
    """The compiled active set failing on an inequality level's slack QP: DAQP takes it."""
    return None


def test_a_failing_level_qp_raises_with_the_level_and_the_flag(monkeypatch):
    monkeypatch.setattr(cascade_state, "slack_active_set", _no_compiled_slack_qp)
    monkeypatch.setattr(cascade_state.daqp, "solve", _iteration_limit)
    levels = [Level.inequality(np.array([[1.0]]), lower=1.0, name="reach")]  # violated at x = 0
    with pytest.raises(HqpError) as info:
        solve(levels)
    assert str(info.value) == (
        "cascade: DAQP failed on level 0 ('reach'): exit flag -4 (iteration limit)"
    )
    assert info.value.backend == "cascade"
    assert set(info.value.problem) == {"H", "f", "A", "bupper", "blower"}


def test_a_failing_hierarchical_solve_raises(monkeypatch):
    monkeypatch.setattr(
        daqp_native.daqp, "solve", lambda *a, **k: (np.zeros(1), 0.0, -6, {"iterations": 0})
    )
    with pytest.raises(HqpError) as info:
        solve([Level.equality(np.array([[1.0]]), 1.0)], backend="daqp")
    assert str(info.value) == (
        "daqp: hierarchical solve failed: exit flag -6 (overdetermined initial active set)"
    )
    assert info.value.backend == "daqp" and "break_points" in info.value.problem


def test_an_infeasible_report_is_retried_loosened(monkeypatch):
    """Round-off can make what the levels above fixed look infeasible: one loosened retry."""
    calls = []
    real = cascade_state.daqp.solve

    def infeasible_once(H, f, A, bupper, blower, *args, **kwargs):
        calls.append(blower.copy())
        if len(calls) == 1:
            return np.zeros(H.shape[0]), 0.0, -1, {"iterations": 1}
        return real(H, f, A, bupper, blower, *args, **kwargs)

    monkeypatch.setattr(cascade_state, "slack_active_set", _no_compiled_slack_qp)
    monkeypatch.setattr(cascade_state.daqp, "solve", infeasible_once)
    sol = solve([Level.inequality(np.array([[1.0]]), lower=1.0)], lb=[-2.0], ub=[2.0])
    np.testing.assert_allclose(sol.x, [1.0])
    first, retry = calls[0], calls[1]  # rows: the bound, then the level's slack row
    assert retry[0] == pytest.approx(first[0] - 3e-9) and retry[1] == first[1]


def test_the_compiled_slack_qp_gives_the_daqp_answer(monkeypatch):
    """The inequality level of the tests above, by the compiled active set (no DAQP QP for
    it) and by DAQP: the same point."""
    levels = [Level.inequality(np.array([[1.0, 1.0]]), lower=1.0, name="reach")]
    qps, real_qp = [], cascade_state._Cascade._qp

    def recorded(self, Hz, fz, slack, where, **kwargs):
        qps.append(where)
        return real_qp(self, Hz, fz, slack, where, **kwargs)

    monkeypatch.setattr(cascade_state._Cascade, "_qp", recorded)
    compiled = solve(levels, lb=[-2.0, 0.2], ub=[2.0, 0.3])
    assert "level 0 ('reach')" not in qps
    monkeypatch.setattr(cascade_state, "slack_active_set", _no_compiled_slack_qp)
    with_daqp = solve(levels, lb=[-2.0, 0.2], ub=[2.0, 0.3])
    assert "level 0 ('reach')" in qps
    np.testing.assert_allclose(compiled.x, [0.7, 0.3], atol=1e-12)
    np.testing.assert_allclose(with_daqp.x, compiled.x, atol=1e-9)
