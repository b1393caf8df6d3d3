"""Kanoun's cascade: one level at a time in the null space of what the levels above fixed.

State, for n variables: a point ``x`` (n,) that meets everything fixed so far, and an
orthonormal basis ``Z`` (n, k) of the directions still free; a level moves ``x`` by ``Z dz``
(dz (k,)). The hard constraints of every step are the bounds ``lb <= x <= ub`` and the
inequality rows kept from the levels above, stacked as ``lo <= C x <= up``.

Per level (rows ``lower <= A x <= upper``, ``M = A Z`` (m, k)):

* consecutive equality levels whose rows are independent in the freedom left are met exactly
  at once: the min-norm solution of the stacked rows (one QR), which is what the level-by-level
  cascade gives. If it breaks hard constraints, they are clamped (held at the side they break,
  solved again). Each level is then met exactly, so it is optimal.
* otherwise, an equality level is ``min ||M dz - (b - A x)||`` under the hard constraints: the
  min-norm least-squares step (QR with column pivoting) if it keeps them; else one step of a
  primal active-set method on the constraints active at x (those the levels above ended on),
  else a DAQP QP that proposes the working set, polished by the active-set method to the exact
  optimum. A level that takes all the freedom left (a posture task) is one strictly convex QP.
  Then ``Z <- Z null(M)``: every optimum of the level has the same ``A x`` (the cost is
  strictly convex in ``A x``), so fixing ``A x`` is exact.
* an inequality level: nothing moves when x meets its rows; otherwise one DAQP dense QP
  ``min ||s||^2 + ||M_eq dz - r_eq||^2`` s.t. ``lower - A x <= M dz + s <= upper - A x``
  (slack ``s`` on its inequality rows, its equality rows in the cost) under the hard
  constraints. Its rows left violated, and its equality rows, are then fixed at their achieved
  value (they are on the same side at every optimum: Kanoun, Escande); its other rows become
  hard constraints, widened to their achieved value.
* last, the minimum-norm point ``min ||x + Z dz||`` of what is left (closed form, or a strictly
  convex QP when a hard constraint binds), so that the answer is unique.

The tolerances are documented in `locoman.hqp.cascade_algebra`, the state in
`locoman.hqp.cascade_state`, the compiled active set and runs of equality levels in
`locoman.hqp.cascade_core`, an equality level or run in one compiled call in
`locoman.hqp.cascade_level`, an inequality level's slack QP in one compiled call in
`locoman.hqp.cascade_slack`.
"""

from __future__ import annotations

import time

from locoman.hqp.cascade_state import _Cascade
from locoman.hqp.level import FloatArray, Level
from locoman.hqp.solution import HqpSolution, LevelInfo, Status
from locoman.hqp.validate import Problem


def _met_block(state: _Cascade, levels: tuple[Level, ...], i: int) -> tuple[int, int, bool]:
    """Meet exactly the longest run of equality levels from ``i`` that `equality_run` can (the
    run stops at an inequality level and at the freedom left), or level i alone by least
    squares when none can. Returns (the index after what was solved: ``i`` when level i does
    not fit in the freedom left, and goes through `_Cascade.equality`; the rank fixed by
    level i alone, or -1 for a run met at once; whether more than least squares was
    needed)."""
    members: list[int] = []
    rows, j = 0, i
    while j < len(levels) and levels[j].kind != "inequality":
        if levels[j].kind == "equality":
            if rows + levels[j].n_rows > state.k:
                break
            members.append(j)
            rows += levels[j].n_rows
        j += 1
    if not members:
        return i, 0, False
    met, rank, constrained = state.equality_run([levels[m] for m in members], levels[i].label(i))
    return (members[met - 1] + 1, -1, constrained) if met else (i + 1, rank, constrained)


def solve_cascade(problem: Problem, x0: FloatArray | None = None) -> HqpSolution:
    """Lexicographic minimum-norm optimum of ``problem`` by the cascade (see module doc).

    Args:
        problem: a checked hierarchy.
        x0: (n,) optional warm start (a previous solution): seeds the DAQP QPs' active sets.
    """
    t_start = time.perf_counter()
    state = _Cascade(problem, x0)
    levels = problem.levels
    steps: list[tuple[int, bool, int, float]] = []  # rank, constrained, iterations, ms
    i = 0
    while i < len(levels):
        t0 = time.perf_counter()
        if levels[i].kind == "equality" and state.k > 0:
            it0 = state.iterations
            j, rank, constrained = _met_block(state, levels, i)
            if j > i:
                ms = (time.perf_counter() - t0) * 1e3
                if rank < 0:
                    steps += [(lv.n_rows, constrained, 0, ms / (j - i)) for lv in levels[i:j]]
                else:
                    steps.append((rank, constrained, state.iterations - it0, ms))
                i = j
                continue
        level = levels[i]
        rank, constrained, it0 = 0, False, state.iterations
        if level.kind != "empty" and state.k > 0:
            solve_level = state.equality if level.kind == "equality" else state.inequality
            rank, constrained = solve_level(level, level.label(i))
        steps.append((rank, constrained, state.iterations - it0, (time.perf_counter() - t0) * 1e3))
        i += 1
    state.minimum_norm()
    x = state.x
    violations = [level.violation(x) for level in levels]
    infos = [
        LevelInfo(level.name, level.kind, level.n_rows, v, rank, constrained, it, ms)
        for level, v, (rank, constrained, it, ms) in zip(levels, violations, steps, strict=True)
    ]
    return HqpSolution(
        x=x,
        level_violations=violations,
        status=Status.OPTIMAL,
        backend="cascade",
        levels=infos,
        time_ms=(time.perf_counter() - t_start) * 1e3,
        iterations=state.iterations,
        freedom=state.k,
    )
