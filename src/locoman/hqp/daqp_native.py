"""DAQP's native hierarchical mode (``daqp.solve(None, None, A, ..., break_points=...)``).

DAQP solves the whole stack in one call: each level's rows are made soft (slack weight
``1/rho_soft``, 1e8 in hierarchical mode) on top of the levels above, which are hardened at
their achieved slack. The variable bounds enter as the first, always feasible, level.

DAQP's answer is not trusted. Its exit flag says whether it finished, not whether the point is
the lexicographic optimum, and on rank-deficient or contradicting rows it stops early (flag -6),
or returns lower levels worse than their optimum. So the violations are recomputed here and the
answer is:

* ``"optimal"`` only when it is certified without further solving: every level and every bound
  is met (each row within ``CERT_TOL * (1 + |side|)``, ``CERT_TOL`` 1e-6 being DAQP's own
  primal tolerance), hence no level can do better;
* ``"uncertified"`` when DAQP finished (flag 1 or 2) but some level is left violated: its
  point is returned as is;
* a :class:`~locoman.errors.HqpError` when DAQP failed (negative flag).
"""

from __future__ import annotations

import time

import daqp
import numpy as np

from locoman.errors import HqpError
from locoman.hqp.cascade import DAQP_EXIT, DAQP_INF
from locoman.hqp.level import FloatArray
from locoman.hqp.solution import HqpSolution, LevelInfo, Status
from locoman.hqp.validate import Problem

EQUALITY = 5  # DAQP sense of an equality row
CERT_TOL = 1e-6


def _met(r: FloatArray, lo: FloatArray, up: FloatArray) -> bool:
    """True when every ``r`` (m,) lies in ``[lo, up]`` within ``CERT_TOL * (1 + |side|)``."""
    lo_ok = r >= lo - CERT_TOL * (1.0 + np.abs(lo))
    up_ok = r <= up + CERT_TOL * (1.0 + np.abs(up))
    return bool(lo_ok.all() and up_ok.all())


def solve_daqp_native(problem: Problem, x0: FloatArray | None = None) -> HqpSolution:
    """Solve ``problem`` with DAQP's hierarchical mode; certify or flag the answer.

    Args:
        problem: a checked hierarchy.
        x0: (n,) optional warm start, passed to DAQP as its primal start.
    """
    t_start = time.perf_counter()
    n = problem.n
    levels = [lv for lv in problem.levels if lv.kind != "empty"]
    A = np.vstack([lv.A for lv in levels]) if levels else np.zeros((0, n))
    lower = np.concatenate([problem.lb] + [lv.lower for lv in levels])
    upper = np.concatenate([problem.ub] + [lv.upper for lv in levels])
    sense = np.where(lower == upper, EQUALITY, 0).astype(np.intc)
    sense[:n] = 0
    ends = np.cumsum([n] + [lv.n_rows for lv in levels]).astype(np.intc)
    x, _, flag, info = daqp.solve(
        None,
        None,
        A,
        np.clip(upper, -DAQP_INF, DAQP_INF),
        np.clip(lower, -DAQP_INF, DAQP_INF),
        sense,
        break_points=ends,
        primal_start=x0,
    )
    if flag < 1:
        raise HqpError(
            f"daqp: hierarchical solve failed: exit flag {flag} ({DAQP_EXIT.get(flag, 'unknown')})",
            backend="daqp",
            problem={
                "A": A,
                "bupper": upper,
                "blower": lower,
                "sense": sense,
                "break_points": ends,
            },
        )
    x = np.asarray(x, dtype=float)
    violations = [lv.violation(x) for lv in problem.levels]
    certified = _met(x, problem.lb, problem.ub) and all(
        _met(lv.A @ x, lv.lower, lv.upper) for lv in levels
    )
    ms = (time.perf_counter() - t_start) * 1e3
    return HqpSolution(
        x=x,
        level_violations=violations,
        status=Status.OPTIMAL if certified else Status.UNCERTIFIED,
        backend="daqp",
        levels=[
            LevelInfo(lv.name, lv.kind, lv.n_rows, v)
            for lv, v in zip(problem.levels, violations, strict=False)
        ],
        time_ms=ms,
        iterations=int(info["iterations"]),
    )
