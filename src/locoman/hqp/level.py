"""One priority level of a hierarchical QP: rows ``lower <= A x <= upper``.

A row is an equality where ``lower == upper``; ``-inf`` in ``lower`` or ``+inf`` in ``upper``
leaves that side free. The level's violation at ``x`` is the squared norm of the distance of
``A x`` to the box ``[lower, upper]``, in the (squared) unit of the rows.

A level is checked once, when it is built, but a defect is raised only when the level enters
:func:`locoman.hqp.solve`, where its index in the hierarchy is known (the message then names the
level and the row). Arrays that already are contiguous float64 are used as given, not copied:
do not modify them after building the level. `equality_levels` builds consecutive equality
levels from one stacked system with a single finiteness check (a controller's stack, each tick).
"""

from __future__ import annotations

from collections.abc import Sequence
from itertools import accumulate

import numpy as np
from numpy.typing import ArrayLike, NDArray

from locoman.errors import InvalidProblem

FloatArray = NDArray[np.float64]


def _bound_vector(value: ArrayLike, m: int, which: str) -> tuple[FloatArray, str | None]:
    """``value`` as an (m,) float vector (a scalar is repeated), or a defect message."""
    v = np.asarray(value, dtype=float)
    if v.ndim == 0:
        return np.full(m, float(v)), None
    if v.shape != (m,):
        return np.zeros(m), f"{which} has shape {v.shape}, expected ({m},) for {m} rows of A"
    return np.ascontiguousarray(v), None


class Level:
    """Rows ``lower <= A x <= upper`` of one priority level.

    Args:
        A: (m, n) row matrix; m may be 0 (an empty level).
        lower: (m,) lower sides, ``-inf`` allowed (a scalar is repeated m times).
        upper: (m,) upper sides, ``+inf`` allowed (a scalar is repeated m times).
        name: label used in messages and in the solution's per-level info.

    Attributes:
        A, lower, upper: the rows, as float64 arrays.
        name: the label.
        kind: ``"equality"`` (every row has ``lower == upper``), ``"inequality"`` or
            ``"empty"`` (no row).
        pinned: (m,) mask of the equality rows (``lower == upper``).
    """

    __slots__ = ("A", "_defect", "kind", "lower", "name", "pinned", "upper")

    def __init__(self, A: ArrayLike, lower: ArrayLike, upper: ArrayLike, *, name: str = ""):
        self.name = str(name)
        self._defect: tuple[int | None, str] | None = None
        try:
            a = np.ascontiguousarray(A, dtype=float)
        except (TypeError, ValueError):
            a = np.zeros((0, 0))
            self._defect = (None, "A is not a numeric array")
        if a.ndim != 2:
            self._defect = self._defect or (None, f"A must be 2-D (rows, n), got shape {a.shape}")
            a = np.zeros((0, 0))
        m = a.shape[0]
        self.A: FloatArray = a
        self.lower, lower_defect = _bound_vector(lower, m, "lower")
        self.upper, upper_defect = _bound_vector(upper, m, "upper")
        shape_defect = lower_defect or upper_defect
        if self._defect is None and shape_defect is not None:
            self._defect = (None, shape_defect)
        if self._defect is None:
            self._defect = _row_defect(self.A, self.lower, self.upper)
        self.pinned = self.lower == self.upper
        if m == 0:
            self.kind = "empty"
        elif self.pinned.all():
            self.kind = "equality"
        else:
            self.kind = "inequality"

    @classmethod
    def equality(cls, A: ArrayLike, b: ArrayLike, *, name: str = "") -> Level:
        """Rows ``A x = b``: A (m, n), b (m,) or a scalar."""
        return cls(A, b, b, name=name)

    @classmethod
    def inequality(
        cls,
        A: ArrayLike,
        lower: ArrayLike | None = None,
        upper: ArrayLike | None = None,
        *,
        name: str = "",
    ) -> Level:
        """Rows ``lower <= A x <= upper``; a side left as None is free (``-inf`` / ``+inf``)."""
        return cls(
            A,
            -np.inf if lower is None else lower,
            np.inf if upper is None else upper,
            name=name,
        )

    @classmethod
    def _checked_equality(
        cls, A: FloatArray, b: FloatArray, pinned: NDArray[np.bool_], name: str
    ) -> Level:
        """Rows ``A x = b`` known to be well formed: A (m, n) contiguous, b (m,) finite, and
        ``pinned`` (m,) all True."""
        level = cls.__new__(cls)
        level.name, level.A, level.lower, level.upper, level.pinned = name, A, b, b, pinned
        level._defect = None
        level.kind = "equality" if A.shape[0] else "empty"
        return level

    @property
    def n_rows(self) -> int:
        """Number of rows m."""
        return int(self.A.shape[0])

    @property
    def n_cols(self) -> int:
        """Number of variables n the rows act on."""
        return int(self.A.shape[1])

    def label(self, index: int) -> str:
        """``level 2 ('com')``: how messages name this level at position ``index``."""
        return f"level {index} ({self.name!r})" if self.name else f"level {index}"

    def check(self, index: int, n: int) -> None:
        """Raise :class:`InvalidProblem` if this level, at position ``index``, is malformed or
        does not act on ``n`` variables."""
        if self._defect is not None:
            row, what = self._defect
            where = self.label(index) if row is None else f"{self.label(index)}, row {row}"
            raise InvalidProblem(f"{where}: {what}", level=index, row=row)
        if self.n_cols != n:
            raise InvalidProblem(
                f"{self.label(index)}: A has {self.n_cols} columns, expected n = {n}", level=index
            )

    def violation(self, x: FloatArray) -> float:
        """Squared norm of the distance of ``A x`` (x: (n,)) to ``[lower, upper]``."""
        if self.kind == "empty":
            return 0.0
        r = self.A @ x
        if self.kind == "equality":
            d = r - self.lower
        else:
            d = r - np.minimum(np.maximum(r, self.lower), self.upper)
        return float(d @ d)

    def __repr__(self) -> str:
        m, n = self.A.shape
        name = f"{self.name!r}, " if self.name else ""
        if self.kind != "inequality":
            return f"Level({name}{self.kind}, {m}x{n})"
        n_eq = int(np.count_nonzero(self.pinned))
        n_two = int(np.count_nonzero(np.isfinite(self.lower) & np.isfinite(self.upper))) - n_eq
        n_one = m - n_eq - n_two
        return (
            f"Level({name}inequality, {m}x{n}: {n_eq} equality, {n_two} two-sided, "
            f"{n_one} one-sided rows)"
        )


def equality_levels(
    A: ArrayLike, b: ArrayLike, sizes: Sequence[int], names: Sequence[str]
) -> list[Level]:
    """Consecutive equality levels of one stacked system ``A x = b`` (A (m, n), b (m,)): level
    i is the next ``sizes[i]`` rows, named ``names[i]``; the levels are views of A and b.

    One finiteness check of the whole system stands for the per-level row checks; when it
    fails, the levels are built one by one, so that `solve` names the level and the row.
    """
    a = np.ascontiguousarray(A, dtype=float)
    r = np.ascontiguousarray(b, dtype=float)
    ends = list(accumulate(sizes))
    if len(names) != len(ends):
        raise InvalidProblem(f"{len(ends)} level sizes but {len(names)} names")
    if a.ndim != 2 or r.shape != (a.shape[0],) or (ends[-1] if ends else 0) != a.shape[0]:
        raise InvalidProblem(
            f"a stacked system of {sum(sizes)} rows needs A (m, n) and b (m,) with m = "
            f"{sum(sizes)}, got shapes {a.shape} and {r.shape}"
        )
    spans = list(zip(names, [0, *ends[:-1]], ends, strict=True))
    if np.isfinite(a).all() and np.isfinite(r).all():
        pinned = np.ones(r.shape[0], dtype=bool)
        make = Level._checked_equality
        return [make(a[i:j], r[i:j], pinned[i:j], str(name)) for name, i, j in spans]
    return [Level.equality(a[i:j], r[i:j], name=name) for name, i, j in spans]


def stacked_levels(
    A: ArrayLike,
    lower: ArrayLike,
    upper: ArrayLike,
    sizes: Sequence[int],
    names: Sequence[str],
) -> list[Level]:
    """Consecutive levels of one stacked system ``lower <= A x <= upper`` (A (m, n), sides
    (m,)): level i is the next ``sizes[i]`` rows, named ``names[i]``, each checked as a
    `Level` (views of the arrays)."""
    a = np.ascontiguousarray(A, dtype=float)
    lo, hi = np.asarray(lower, dtype=float), np.asarray(upper, dtype=float)
    ends = list(accumulate(sizes))
    if len(names) != len(ends):
        raise InvalidProblem(f"{len(ends)} level sizes but {len(names)} names")
    if a.ndim != 2 or lo.shape != (a.shape[0],) or hi.shape != lo.shape:
        raise InvalidProblem(
            f"a stacked system needs A (m, n), lower (m,) and upper (m,), got shapes "
            f"{a.shape}, {lo.shape} and {hi.shape}"
        )
    if (ends[-1] if ends else 0) != a.shape[0]:
        raise InvalidProblem(f"level sizes add up to {sum(sizes)}, A has {a.shape[0]} rows")
    spans = zip(names, [0, *ends[:-1]], ends, strict=True)
    return [Level(a[i:j], lo[i:j], hi[i:j], name=name) for name, i, j in spans]


def _row_defect(A: FloatArray, lower: FloatArray, upper: FloatArray) -> tuple[int, str] | None:
    """First defect of the rows (row index, message), or None. Checks, in order: non-finite
    entries of A, NaN sides, ``lower = +inf`` / ``upper = -inf``, ``lower > upper``. Well-formed
    rows (the common case) pass one vectorized test; the ordered search runs only if it fails."""
    if np.isfinite(A).all():
        if lower is upper:  # equality rows: well formed when finite
            if np.isfinite(lower).all():
                return None
        elif ((lower <= upper) & (lower < np.inf) & (upper > -np.inf)).all():  # NaN fails
            return None
    bad = ~np.isfinite(A)
    if bad.any():
        row, col = (int(i) for i in np.argwhere(bad)[0])
        return row, f"A[{row}, {col}] is {A[row, col]} (A must be finite)"
    checks = (
        (np.isnan(lower), "lower is nan"),
        (np.isnan(upper), "upper is nan"),
        (lower == np.inf, "lower is +inf (only -inf is allowed)"),
        (upper == -np.inf, "upper is -inf (only +inf is allowed)"),
    )
    for mask, what in checks:
        if mask.any():
            return int(np.argmax(mask)), what
    crossed = lower > upper
    if crossed.any():
        row = int(np.argmax(crossed))
        return row, f"lower > upper ({lower[row]:g} > {upper[row]:g})"
    return None
