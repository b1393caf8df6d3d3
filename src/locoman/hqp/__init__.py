"""Hierarchical QP with strict priorities (Kanoun's cascade) and DAQP's hierarchical mode.

Example::

    from locoman.hqp import Level, solve

    sol = solve([Level.inequality(J_com, upper=margin, name="com"),
                 Level.equality(J_hand, e_hand, name="hand")], lb=dq_min, ub=dq_max)
    sol.x, sol.level_violations, sol.status
"""

from locoman.hqp.backends import BACKENDS, DEFAULT_BACKEND, solve, solve_equalities, solve_rows
from locoman.hqp.level import Level
from locoman.hqp.solution import HqpSolution, LevelInfo, Status

__all__ = [
    "BACKENDS",
    "DEFAULT_BACKEND",
    "HqpSolution",
    "Level",
    "LevelInfo",
    "Status",
    "solve",
    "solve_equalities",
    "solve_rows",
]
