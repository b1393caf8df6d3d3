"""Input checks of a hierarchical QP; produces a :class:`Problem` that backends trust."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from locoman.errors import InvalidProblem
from locoman.hqp.level import FloatArray, Level


@dataclass(frozen=True)
class Problem:
    """A checked hierarchy.

    Attributes:
        levels: the levels, highest priority first; each acts on n variables.
        n: number of variables.
        lb, ub: (n,) hard variable bounds (``-inf`` / ``+inf`` where free).
        bounded: indices (nb,) of the variables with at least one finite bound.
    """

    levels: tuple[Level, ...]
    n: int
    lb: FloatArray
    ub: FloatArray
    bounded: np.ndarray


def _bound(value: ArrayLike | None, n: int, which: str, free: float) -> FloatArray:
    if value is None:
        return np.full(n, free)
    v = np.asarray(value, dtype=float)
    if v.ndim == 0:
        v = np.full(n, float(v))
    if v.shape != (n,):
        raise InvalidProblem(f"{which} has shape {v.shape}, expected ({n},)")
    wrong = np.isnan(v) | (v == -free)
    if wrong.any():
        i = int(np.argmax(wrong))
        allowed = "-inf" if free < 0 else "+inf"
        what = "nan" if np.isnan(v[i]) else f"{v[i]:+}"
        raise InvalidProblem(
            f"{which}[{i}] is {what} (only finite values and {allowed} are allowed)", row=i
        )
    return np.ascontiguousarray(v)


def validate_problem(
    levels: Sequence[Level], lb: ArrayLike | None, ub: ArrayLike | None
) -> Problem:
    """Check ``levels`` and the bounds; raise :class:`InvalidProblem` naming the level and row.

    ``n`` is the column count of the first level (of ``lb`` or ``ub`` without levels).
    """
    levels = tuple(levels)
    for i, level in enumerate(levels):
        if not isinstance(level, Level):
            raise InvalidProblem(
                f"level {i}: expected a Level, got {type(level).__name__}", level=i
            )
    if levels:
        n = levels[0].n_cols
    else:
        sizes = [np.size(b) for b in (lb, ub) if b is not None and np.ndim(b) == 1]
        if not sizes:
            raise InvalidProblem(
                "no levels and no bound vectors: the number of variables is unknown"
            )
        n = sizes[0]
    for i, level in enumerate(levels):
        level.check(i, n)
    lower = _bound(lb, n, "lb", -np.inf)
    upper = _bound(ub, n, "ub", np.inf)
    crossed = lower > upper
    if crossed.any():
        i = int(np.argmax(crossed))
        raise InvalidProblem(
            f"bounds contradict at index {i}: lb > ub ({lower[i]:g} > {upper[i]:g})", row=i
        )
    bounded = np.flatnonzero(np.isfinite(lower) | np.isfinite(upper))
    return Problem(levels=levels, n=n, lb=lower, ub=upper, bounded=bounded)


def validate_start(x0: ArrayLike, n: int) -> FloatArray:
    """A warm start (n,), finite."""
    x = np.asarray(x0, dtype=float)
    if x.shape != (n,):
        raise InvalidProblem(f"x0 has shape {x.shape}, expected ({n},)")
    bad = ~np.isfinite(x)
    if bad.any():
        i = int(np.argmax(bad))
        raise InvalidProblem(f"x0[{i}] is {x[i]} (x0 must be finite)", row=i)
    return x
