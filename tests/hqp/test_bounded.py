"""The controller's solver (`locoman.hqp.bounded`): equality levels under bounds, by a primal
active set on the bounds with a KKT certificate, against the independent reference."""

from itertools import accumulate
from pathlib import Path

import numpy as np
import pytest

from locoman.hqp import solve_equalities
from locoman.hqp.bounded import WorkingSet, certify, solve_bounded

from .reference import reference_solve

TOL = 1e-6  # |v - v_ref| <= TOL * max(1, v_ref) on every level


def _draw(seed: int, *, pin: bool = False):
    """Equality levels under bounds: n in [8, 40], 2 to 6 levels, duplicated rows (rank
    deficiency), a level contradicting the one above, tight and infinite bounds, and with
    ``pin`` some ``lb == ub`` (which the reference's box cannot take: ProxQP calls it
    infeasible)."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(8, 41))
    blocks = []
    for i in range(int(rng.integers(2, 7))):
        m = int(rng.integers(1, max(2, n // 2)))
        A = rng.standard_normal((m, n))
        b = rng.standard_normal(m)
        if m > 2 and rng.random() < 0.4:
            A[-1] = 2.0 * A[0]
        if i and rng.random() < 0.4:  # contradicts rows of the level above
            A[:1] = blocks[-1][0][:1]
            b[:1] = blocks[-1][1][:1] + 1.0
        blocks.append((A, b))
    half = rng.uniform(0.05, 0.6, n)
    centre = rng.uniform(-0.2, 0.2, n)
    lb, ub = centre - half, centre + half
    free = rng.random(n) < 0.2
    lb[free], ub[free] = -np.inf, np.inf
    pinned = (~free) & (rng.random(n) < 0.05) & pin
    ub[pinned] = lb[pinned]
    A = np.vstack([a for a, _ in blocks])
    b = np.concatenate([v for _, v in blocks])
    sizes = [a.shape[0] for a, _ in blocks]
    return A, b, sizes, lb, ub


def _solve(A, b, sizes, lb, ub, **warm):
    names = [f"level {i}" for i in range(len(sizes))]
    return solve_bounded(A, b, sizes, names, lb, ub, **warm)


def _reference(A, b, sizes, lb, ub):
    ends = list(accumulate(sizes))
    levels = [(A[i:j], b[i:j], b[i:j]) for i, j in zip([0, *ends[:-1]], ends, strict=True)]
    return reference_solve(levels, A.shape[1], lb, ub)


@pytest.mark.parametrize("seed", range(40))
def test_random_bounded_hierarchies_agree_with_the_reference(seed):
    A, b, sizes, lb, ub = _draw(seed)
    sol, _ = _solve(A, b, sizes, lb, ub)
    ref = _reference(A, b, sizes, lb, ub)
    assert sol.status == "optimal"
    for i, (v, v_ref) in enumerate(zip(sol.level_violations, ref.optima, strict=True)):
        assert abs(v - v_ref) <= TOL * max(1.0, v_ref), (seed, i, v, v_ref)
    assert np.all(sol.x >= lb - 1e-9) and np.all(sol.x <= ub + 1e-9)


@pytest.mark.parametrize("seed", range(20))
def test_pinned_bounds_agree_with_the_general_cascade(seed):
    A, b, sizes, lb, ub = _draw(seed, pin=True)
    sol, _ = _solve(A, b, sizes, lb, ub)
    names = [f"level {i}" for i in range(len(sizes))]
    cascade = solve_equalities(A, b, sizes, names, lb, ub, backend="cascade")
    assert sol.status == "optimal"
    for v, v_ref in zip(sol.level_violations, cascade.level_violations, strict=True):
        assert abs(v - v_ref) <= TOL * max(1.0, v_ref)
    assert np.all(sol.x >= lb - 1e-9) and np.all(sol.x <= ub + 1e-9)


@pytest.mark.parametrize("seed", [2, 5, 11])
def test_any_warm_start_gives_the_same_answer(seed):
    A, b, sizes, lb, ub = _draw(seed)
    cold, work = _solve(A, b, sizes, lb, ub)
    n = A.shape[1]
    rng = np.random.default_rng(seed)
    wrong = np.flatnonzero(np.isfinite(lb) & (rng.random(n) < 0.5))
    guesses = [
        (work,),
        (WorkingSet(wrong, rng.random(wrong.size) < 0.5), work),
        (WorkingSet(work.index, ~work.upper),),
    ]
    for warm in guesses:
        sol, _ = _solve(A, b, sizes, lb, ub, warm=warm, x0=rng.uniform(lb.clip(-1), ub.clip(max=1)))
        assert sol.status == "optimal"
        np.testing.assert_allclose(sol.level_violations, cold.level_violations, atol=1e-9)
        np.testing.assert_allclose(sol.x, cold.x, atol=1e-7)


def test_the_certificate_accepts_the_optimum_and_rejects_the_other_order():
    """The optimum of the levels in the other order meets every bound but is not the
    lexicographic optimum of these levels: the KKT check must say so."""
    for seed in range(40):
        A, b, sizes, lb, ub = _draw(seed, pin=True)
        if len(sizes) < 2:
            continue
        ends = list(accumulate(sizes))
        sol, work = _solve(A, b, sizes, lb, ub)
        pinned = lb[work.index] == ub[work.index]
        assert certify(A, b, ends, sol.x, work, pinned).optimal
        first, second = slice(0, ends[0]), slice(ends[0], ends[1])
        swapped = np.vstack([A[second], A[first], A[ends[1] :]])
        rhs = np.concatenate([b[second], b[first], b[ends[1] :]])
        other, _ = _solve(swapped, rhs, [sizes[1], sizes[0], *sizes[2:]], lb, ub)
        worse = np.sum((A[first] @ other.x - b[first]) ** 2) > sol.level_violations[0] + 1e-6
        if worse:
            at_up = ub - other.x <= 1e-9 * (1 + np.abs(ub))
            at_lo = (other.x - lb <= 1e-9 * (1 + np.abs(lb))) & ~at_up
            index = np.flatnonzero(at_up | at_lo)
            active = WorkingSet(index, at_up[index])
            assert not certify(A, b, ends, other.x, active, lb[index] == ub[index]).optimal
            return
    pytest.fail("no draw where the other order is worse")


def test_when_the_cascade_fails_the_checked_daqp_answer_is_returned(monkeypatch):
    """The last resort: the active set gives up and the cascade raises; the answer is DAQP's,
    judged by the certificate (infinite bounds are never active, pinned ones are free)."""
    from locoman.errors import HqpError
    from locoman.hqp import bounded

    def give_up(A, b, ends, lb, ub, *, work, x0, alternatives=()):
        return bounded.BoundedResult(np.clip(np.zeros(A.shape[1]), lb, ub), work, 60, False)

    def fail(*args, **kwargs):
        raise HqpError("cascade: DAQP failed", backend="cascade")

    monkeypatch.setattr(bounded, "_compiled", lambda *args: None)  # gives up too
    monkeypatch.setattr(bounded, "active_set", give_up)
    monkeypatch.setattr(bounded, "solve_cascade", fail)
    for seed in range(10):
        A, b, sizes, lb, ub = _draw(seed, pin=True)
        sol, work = _solve(A, b, sizes, lb, ub)
        assert sol.backend == "daqp" and sol.status in ("optimal", "uncertified")
        assert np.isfinite(np.where(work.upper, ub[work.index], lb[work.index])).all()


def test_a_stale_warm_start_still_gives_the_exact_optimum():
    """A tick of the conflicting control benchmark (JVRC-1, the palm target out of reach)
    warm started from the working sets of the two ticks before, DAQP's proposal last: the
    active set's rounds release bounds whose multipliers shrink to 1e-7 (a relative
    stationarity tolerance of 1e-7 accepted that point: the hand level 6e-6 above its optimum,
    the posture 9 % below). Every start must give the optimum of the cold solve and of the
    general cascade."""
    data = np.load(Path(__file__).parent / "data" / "stale_warm_start.npz")
    A, b, lb, ub = data["A"], data["b"], data["lb"], data["ub"]
    sizes = data["sizes"].tolist()
    warm = (
        WorkingSet(data["warm_index"], data["warm_upper"]),
        WorkingSet(data["warm2_index"], data["warm2_upper"]),
    )
    cold, _ = _solve(A, b, sizes, lb, ub)
    stale, _ = _solve(A, b, sizes, lb, ub, warm=warm, x0=data["x0"])
    names = [f"level {i}" for i in range(len(sizes))]
    cascade = solve_equalities(A, b, sizes, names, lb, ub, backend="cascade")
    for sol in (cold, stale):
        assert sol.status == "optimal"
        for v, v_ref in zip(sol.level_violations, cascade.level_violations, strict=True):
            assert abs(v - v_ref) <= 1e-7 * max(1.0, v_ref), (sol.level_violations, v_ref)
    np.testing.assert_allclose(stale.x, cold.x, atol=1e-9)


@pytest.mark.parametrize("seed", range(30))
def test_wrong_warm_starts_give_the_optimum_of_the_cold_solve_and_of_the_cascade(seed):
    """Random working sets (bounds of 40 % of the variables at a random side), the optimum's
    with every side flipped, a random x0, DAQP's proposal first or last: x is the cold
    solve's to 1e-9, whose level values are the general cascade's to 1e-9."""
    A, b, sizes, lb, ub = _draw(seed, pin=seed % 2 == 1)
    cold, work = _solve(A, b, sizes, lb, ub)
    names = [f"level {i}" for i in range(len(sizes))]
    cascade = solve_equalities(A, b, sizes, names, lb, ub, backend="cascade")
    for v, v_ref in zip(cold.level_violations, cascade.level_violations, strict=True):
        assert abs(v - v_ref) <= 1e-9 * max(1.0, v_ref)
    rng = np.random.default_rng(seed)
    flipped = WorkingSet(work.index, ~work.upper)
    for trial in range(4):
        index = np.flatnonzero(np.isfinite(lb) & (rng.random(A.shape[1]) < 0.4))
        wrong = WorkingSet(index, rng.random(index.size) < 0.5)
        x0 = rng.uniform(lb.clip(-1), ub.clip(max=1))
        sol, _ = _solve(
            A, b, sizes, lb, ub, warm=(wrong, flipped), x0=x0, daqp_first=trial % 2 == 0
        )
        assert sol.status == "optimal"
        np.testing.assert_allclose(sol.x, cold.x, rtol=0, atol=1e-9)
