"""The certificate from the target's own factorization (`locoman.hqp.multipliers_core`)
against the null-space certificate (`locoman.hqp.certificate.certify`), computed
independently: never a pass that `certify` refuses, and a pass on every controller tick's
optimum (so the compiled loop does not build the null-space bases there)."""

from itertools import accumulate

import numpy as np
import pytest

from locoman.hqp.bounded import solve_bounded
from locoman.hqp.bounded_core import _clip, _target
from locoman.hqp.certificate import WorkingSet, certify
from locoman.hqp.multipliers_core import certified

from .test_bounded import _draw
from .test_bounded_core import _record


def _verdicts(A, b, sizes, lb, ub, work: WorkingSet) -> tuple[bool, bool] | None:
    """(multipliers, null spaces) verdicts on the target of ``work``; None when the target
    leaves the bounds (no certificate is asked there)."""
    n = A.shape[1]
    held, upper = np.zeros(n, dtype=bool), np.zeros(n, dtype=bool)
    held[work.index], upper[work.index] = True, work.upper
    x = np.zeros(n)
    x[held] = np.where(upper[held], ub[held], lb[held])
    starts = np.array([0, *accumulate(sizes)], dtype=np.int64)
    levels = len(sizes)
    bases, dims = np.zeros((levels + 1, n, n)), np.full(levels + 1, -1, dtype=np.int64)
    t, factors = _target(A, b, starts, x, held, bases, dims, False)
    with np.errstate(invalid="ignore"):
        if np.any(t > ub + 1e-9 * (1.0 + np.abs(ub))) or np.any(t < lb - 1e-9 * (1.0 + np.abs(lb))):
            return None
    t = _clip(t, lb, ub)
    fast = certified(A, b, starts, t, held, upper, lb, ub, factors)
    pinned = lb[work.index] == ub[work.index]
    return bool(fast), certify(A, b, list(starts[1:]), t, work, pinned).optimal


@pytest.mark.parametrize("motion", ["normal", "conflicting"])
def test_every_controller_tick_is_proven_by_its_multipliers(motion):
    """Every tick of a one-step walk of `locoman bench control`: the optimum's working set's
    target passes both certificates."""
    for A, b, sizes, names, lb, ub in _record(motion):
        _, work = solve_bounded(A, b, sizes, names, lb, ub)
        assert _verdicts(A, b, sizes, lb, ub, work) == (True, True)


def test_a_pass_is_never_refused_by_the_null_space_certificate():
    """40 random hierarchies (duplicated rows, contradicting levels, pinned bounds): at the
    optimum's working set and at working sets one bound larger (at a random side) or one
    smaller, every pass of the multipliers is a pass of `certify`; the optimum passes
    `certify`, and many other sets fail it (so the check is exercised)."""
    refused = 0
    for seed in range(40):
        A, b, sizes, lb, ub = _draw(seed, pin=seed % 2 == 1)
        names = [f"level {i}" for i in range(len(sizes))]
        _, work = solve_bounded(A, b, sizes, names, lb, ub, compiled=False)
        rng = np.random.default_rng(seed)
        sets = [work]
        held = np.isin(np.arange(A.shape[1]), work.index)
        for j in rng.permutation(np.flatnonzero(np.isfinite(lb) & ~held))[:6]:
            side = bool(rng.random() < 0.5)
            sets.append(WorkingSet(np.append(work.index, j), np.append(work.upper, side)))
        for c in range(work.index.size):
            keep = np.arange(work.index.size) != c
            sets.append(WorkingSet(work.index[keep], work.upper[keep]))
        verdicts = [_verdicts(A, b, sizes, lb, ub, w) for w in sets]
        assert verdicts[0] is not None and verdicts[0][1], seed
        for verdict in verdicts:
            if verdict is not None:
                fast, slow = verdict
                assert slow or not fast, seed
                refused += not slow
    assert refused >= 40
