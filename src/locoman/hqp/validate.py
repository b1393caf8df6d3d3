"""Input checks of a hierarchical QP; produces a :class:`Problem` that backends trust."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from locoman.errors import InvalidProblem
from locoman.hqp.level import FloatArray, Level


@dataclass(frozen=True, slots=True)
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
    """``value`` as an (n,) vector (a scalar is repeated, None is ``free`` everywhere)."""
    if value is None:
        return np.full(n, free)
    v = np.asarray(value, dtype=float)
    if v.ndim == 0:
        return np.full(n, float(v))
    if v.shape != (n,):
        raise InvalidProblem(f"{which} has shape {v.shape}, expected ({n},)")
    return v


def _bound_defect(lower: FloatArray, upper: FloatArray) -> InvalidProblem:
    """The first defect of the bounds: a NaN or a wrong infinity in lb, then in ub, then
    ``lb > ub``."""
    for which, v, wrong_inf, allowed in (
        ("lb", lower, np.inf, "-inf"),
        ("ub", upper, -np.inf, "+inf"),
    ):
        wrong = np.isnan(v) | (v == wrong_inf)
        if wrong.any():
            i = int(np.argmax(wrong))
            what = "nan" if np.isnan(v[i]) else f"{v[i]:+}"
            return InvalidProblem(
                f"{which}[{i}] is {what} (only finite values and {allowed} are allowed)", row=i
            )
    i = int(np.argmax(lower > upper))
    return InvalidProblem(
        f"bounds contradict at index {i}: lb > ub ({lower[i]:g} > {upper[i]:g})", row=i
    )


def validate_problem(
    levels: Sequence[Level], lb: ArrayLike | None, ub: ArrayLike | None
) -> Problem:
    """Check ``levels`` and the bounds; raise :class:`InvalidProblem` naming the level and row.

    ``n`` is the column count of the first level (of ``lb`` or ``ub`` without levels).
    """
    levels = tuple(levels)
    if levels:
        n = levels[0].n_cols if isinstance(levels[0], Level) else 0
    else:
        sizes = [np.size(b) for b in (lb, ub) if b is not None and np.ndim(b) == 1]
        if not sizes:
            raise InvalidProblem(
                "no levels and no bound vectors: the number of variables is unknown"
            )
        n = sizes[0]
    for i, level in enumerate(levels):
        if not isinstance(level, Level):
            raise InvalidProblem(
                f"level {i}: expected a Level, got {type(level).__name__}", level=i
            )
        level.check(i, n)
    lower = _bound(lb, n, "lb", -np.inf)
    upper = _bound(ub, n, "ub", np.inf)
    if lb is None and ub is None:
        return Problem(levels=levels, n=n, lb=lower, ub=upper, bounded=np.zeros(0, dtype=int))
    if not ((lower <= upper) & (lower < np.inf) & (upper > -np.inf)).all():  # NaN fails too
        raise _bound_defect(lower, upper)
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
