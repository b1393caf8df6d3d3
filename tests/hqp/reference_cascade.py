"""Recorded answers of the cascade, so that a faster cascade can be checked to give the same.

The problems: the random hierarchies of `locoman bench hqp` (n = 20, 40, 60, 100), those of
``test_random.py`` (60 seeds), whole-body ones, and the HQPs the planner builds on its way to
the ground ball at 2 m (every iteration of one plan, in the planner's order). For each, the
problem itself (levels and bounds) and the cascade's ``x`` and level violations.

``python tests/hqp/reference_cascade.py`` rewrites ``data/cascade_reference.npz`` from the
current code: run it only on a commit whose cascade is the reference.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from locoman.hqp import solve
from locoman.hqp.level import Level
from locoman.hqp.problems import Hierarchy, random_hierarchy, whole_body_hierarchy

DATA = Path(__file__).parent / "data" / "cascade_reference.npz"


def bench_problems() -> list[Hierarchy]:
    """`locoman bench hqp`'s random hierarchies (its seed 0 and draw order)."""
    rng = np.random.default_rng(0)
    return [random_hierarchy(rng, n, 5, p_empty=0.0) for n in (20, 40, 60, 100)]


def random_problems() -> list[Hierarchy]:
    """``test_random.py``'s 60 seeded draws (n in [5, 80], 2 to 8 levels)."""
    problems = []
    for seed in range(60):
        rng = np.random.default_rng(seed)
        n = int(rng.integers(5, 81))
        n_levels = int(rng.integers(2, 9))
        problems.append(random_hierarchy(rng, n, n_levels, bounds=bool(rng.random() < 0.5)))
    return problems


def whole_body_problems() -> list[Hierarchy]:
    """Whole-body hierarchies, a typical tick and one at the joint limits, 3 seeds each."""
    return [
        whole_body_hierarchy(np.random.default_rng(seed), reach=reach)
        for reach in (1.0, 20.0)
        for seed in range(3)
    ]


def planner_problems() -> list[Hierarchy]:
    """Every HQP of one plan to the ground ball at 2 m (captured from the planner's calls)."""
    from locoman.planning import FootstepPlanner, planner
    from locoman.robots import Robot

    captured: list[Hierarchy] = []
    original = planner.solve

    def capture(levels, lb=None, ub=None, **kwargs):  # type: ignore[no-untyped-def]
        captured.append((list(levels), lb, ub))
        return original(levels, lb=lb, ub=ub, **kwargs)

    planner.solve = capture
    try:
        FootstepPlanner(Robot()).plan((2.0, 0.0, 0.10))
    finally:
        planner.solve = original
    return captured


def all_problems() -> dict[str, list[Hierarchy]]:
    """Every family above, by name."""
    return {
        "bench": bench_problems(),
        "random": random_problems(),
        "whole_body": whole_body_problems(),
        "planner": planner_problems(),
    }


def _flatten(problems: dict[str, list[Hierarchy]]) -> dict[str, np.ndarray]:
    out: dict[str, np.ndarray] = {}
    for family, items in problems.items():
        out[f"{family}/count"] = np.array(len(items))
        for i, (levels, lb, ub) in enumerate(items):
            key = f"{family}/{i}"
            out[f"{key}/levels"] = np.array(len(levels))
            for j, lv in enumerate(levels):
                out[f"{key}/{j}/A"], out[f"{key}/{j}/lower"] = lv.A, lv.lower
                out[f"{key}/{j}/upper"] = lv.upper
            if lb is not None:
                out[f"{key}/lb"], out[f"{key}/ub"] = lb, ub
            sol = solve(levels, lb, ub, backend="cascade")
            out[f"{key}/x"] = sol.x
            out[f"{key}/violations"] = np.asarray(sol.level_violations)
    return out


def load() -> list[tuple[str, Hierarchy, np.ndarray, np.ndarray]]:
    """The recorded problems: (name, hierarchy, x, level violations) each."""
    data = np.load(DATA)
    families = sorted({k.split("/")[0] for k in data.files})
    out = []
    for family in families:
        for i in range(int(data[f"{family}/count"])):
            key = f"{family}/{i}"
            levels = [
                Level(data[f"{key}/{j}/A"], data[f"{key}/{j}/lower"], data[f"{key}/{j}/upper"])
                for j in range(int(data[f"{key}/levels"]))
            ]
            lb = data[f"{key}/lb"] if f"{key}/lb" in data.files else None
            ub = data[f"{key}/ub"] if f"{key}/ub" in data.files else None
            out.append((key, (levels, lb, ub), data[f"{key}/x"], data[f"{key}/violations"]))
    return out


if __name__ == "__main__":
    DATA.parent.mkdir(exist_ok=True)
    np.savez_compressed(DATA, **_flatten(all_problems()))
    print(f"wrote {DATA}")
