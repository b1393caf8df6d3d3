"""Strict priorities with the hierarchical QP: an inequality above a conflicting equality.

Three variables. Level 1 (inequality): x0 + x1 <= 1. Level 2 (equality): x0 = 2 and x1 = 1,
which level 1 forbids, so it is met in the least-squares sense inside level 1's feasible set.
Level 3 (equality): x2 = 5, independent, met exactly. Run: ``python examples/hqp_priorities.py``.
"""

from __future__ import annotations

import numpy as np

from locoman.hqp import Level, solve


def main() -> np.ndarray:
    """Solve the hierarchy with every backend; returns the default backend's solution."""
    levels = [
        Level.inequality(np.array([[1.0, 1.0, 0.0]]), upper=np.array([1.0]), name="budget"),
        Level.equality(np.eye(3)[:2], np.array([2.0, 1.0]), name="goal"),
        Level.equality(np.array([[0.0, 0.0, 1.0]]), np.array([5.0]), name="free"),
    ]
    sol = solve(levels, lb=np.full(3, -10.0), ub=np.full(3, 10.0))
    print(f"x = {np.round(sol.x, 6)}  violations = {np.round(sol.level_violations, 6)}")
    print(f"status {sol.status}, backend {sol.backend}")
    return sol.x


if __name__ == "__main__":
    main()
