"""`solve_bounded` over a sequence of problems of one size, warm started tick to tick.

A controller poses one problem per tick, and its working set rarely changes: `WarmBounded`
keeps the last two ticks' working sets as masks and the last x, and solves a tick by
compiled calls (`bounded.compiled_active_set`) from them: one round from the last tick's set
(the one before tried at once when it fails), then, if that does not certify, the active set
from DAQP's proposal (when the working set moves, DAQP's active bounds are most often right:
a tick of 10 to 20 bound changes one at a time becomes a few); after a tick that needed more
than one target, DAQP's proposal first. The answer is the unique lexicographic minimum-norm
optimum, `solve_bounded`'s (the tests compare them tick by tick); when the compiled loop
does not certify, `solve_bounded` itself runs (its Python loop) with the same warm starts.
The solution is built when asked (`WarmBounded.solution`): the tick only computes x.
"""

from __future__ import annotations

import time
from itertools import accumulate

import numpy as np

from locoman.hqp.bounded import (
    MAX_ROUNDS,
    Masks,
    WorkingSet,
    _masks,
    _solution,
    _working,
    active_masks,
    compiled_active_set,
    daqp_x,
    solve_bounded,
)
from locoman.hqp.level import FloatArray
from locoman.hqp.solution import HqpSolution, Status


class WarmBounded:
    """The lexicographic optimum of consecutive equality levels under bounds, tick after tick.

    Args:
        n: number of variables of every problem.
    """

    def __init__(self, n: int):
        self.n = int(n)
        self._last: Masks = (np.zeros(self.n, dtype=bool), np.zeros(self.n, dtype=bool))
        self._before: Masks = (np.zeros(self.n, dtype=bool), np.zeros(self.n, dtype=bool))
        self.x: FloatArray | None = None
        self.rounds = 0  # targets the last tick computed
        self.ticks = 0
        self._answer: tuple[list[float], list[int], list[str], HqpSolution | None] | None = None
        self.time_ms = 0.0
        self._starts: dict[tuple[int, ...], np.ndarray] = {}  # each level's first row, by sizes

    def solve(
        self,
        A: FloatArray,
        b: FloatArray,
        sizes: list[int],
        names: list[str],
        lb: FloatArray,
        ub: FloatArray,
    ) -> FloatArray:
        """x (n,) of this tick's problem (`solve_bounded`'s arguments), warm started from the
        last ticks'; its `solution` on demand."""
        t0 = time.perf_counter()
        first = (self._last[0].copy(), self._last[1].copy())
        second = self._before
        moving = self.rounds > 1
        if moving:  # the working set moves: DAQP's proposal first
            first, second = (
                active_masks(daqp_x(A, b, sizes, names, lb, ub), lb, ub),
                self._last,
            )
        starts = self._starts.get(tuple(sizes))
        if starts is None:
            starts = self._starts[tuple(sizes)] = np.array([0, *accumulate(sizes)], np.int64)
        fast = compiled_active_set(
            A, b, starts, lb, ub, self.x, first, second, MAX_ROUNDS if moving else 1
        )
        extra = 0
        if fast is None and not moving:  # the warm starts failed: DAQP's proposal, then on
            extra = 1
            first = active_masks(daqp_x(A, b, sizes, names, lb, ub), lb, ub)
            second = (self._last[0].copy(), self._last[1].copy())
            fast = compiled_active_set(A, b, starts, lb, ub, self.x, first, second)
        if fast is not None:
            x, rounds, violations = fast
            self.rounds = rounds + extra
            self._answer = (violations.tolist(), sizes, names, None)
        else:
            solution, work = solve_bounded(
                A,
                b,
                sizes,
                names,
                lb,
                ub,
                warm=(_working(*self._last), _working(*self._before))[: self.ticks],
                x0=self.x,
                daqp_first=self.rounds > 1,
                compiled=False,
            )
            x, self.rounds, first = solution.x, solution.iterations, _masks(work, self.n)
            self._answer = (solution.level_violations, sizes, names, solution)
        self._before, self._last, self.x = self._last, first, x
        self.ticks += 1
        self.time_ms = (time.perf_counter() - t0) * 1e3
        return x

    @property
    def solution(self) -> HqpSolution | None:
        """The last tick's solution (None before the first)."""
        if self._answer is None or self.x is None:
            return None
        violations, sizes, names, solution = self._answer
        if solution is None:
            solution = _solution(
                self.x, violations, sizes, names, Status.OPTIMAL, "bounded", self.rounds
            )
            solution.time_ms = self.time_ms
            self._answer = (violations, sizes, names, solution)
        return solution

    @property
    def work(self) -> WorkingSet:
        """The last tick's working set."""
        return _working(*self._last)
