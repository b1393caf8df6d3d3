"""Result of a hierarchical QP solve: the point, each level's violation, status and timings."""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import StrEnum

import numpy as np
from numpy.typing import NDArray


class Status(StrEnum):
    """How far a returned solution can be trusted (compares equal to its string value)."""

    OPTIMAL = "optimal"
    """Lexicographic optimum (each level optimal without degrading the levels above)."""
    UNCERTIFIED = "uncertified"
    """The backend returned a point it cannot prove lexicographically optimal."""

    def __str__(self) -> str:
        return self.value


@dataclass(slots=True)
class LevelInfo:
    """What happened to one level.

    Attributes:
        name: the level's name.
        kind: ``"equality"``, ``"inequality"`` or ``"empty"``.
        rows: number of rows m.
        violation: squared norm of the level's violation at the solution.
        rank: directions of the remaining freedom this level consumed (rows fixed as
            equalities, after removing dependent ones); -1 when the backend does not say.
        qp: True when the level needed a dense QP (False: closed form, or already satisfied).
        iterations: active-set iterations of that QP (0 without a QP).
        time_ms: wall time spent on the level [ms].
    """

    name: str
    kind: str
    rows: int
    violation: float
    rank: int = -1
    qp: bool = False
    iterations: int = 0
    time_ms: float = 0.0


@dataclass
class HqpSolution:
    """Solution of a strict-priority hierarchy.

    Attributes:
        x: (n,) the point; the minimum-norm lexicographic optimum for backend ``cascade``.
        level_violations: squared norm of each level's violation at ``x``, highest first.
        status: :class:`Status` (``"optimal"`` or ``"uncertified"``).
        backend: name of the backend that produced ``x``.
        levels: per-level :class:`LevelInfo`, in priority order.
        time_ms: wall time of the whole call, validation included [ms].
        iterations: total QP iterations.
        freedom: dimension of the null space left after the last level (cascade), else -1.
    """

    x: NDArray[np.float64]
    level_violations: list[float]
    status: Status
    backend: str
    levels: list[LevelInfo] = field(default_factory=list)
    time_ms: float = 0.0
    iterations: int = 0
    freedom: int = -1

    @property
    def optimal(self) -> bool:
        """True when ``status`` is ``"optimal"``."""
        return self.status is Status.OPTIMAL

    def __repr__(self) -> str:
        viol = ", ".join(f"{v:.3g}" for v in self.level_violations)
        return (
            f"HqpSolution(status={self.status.value!r}, backend={self.backend!r}, "
            f"n={self.x.shape[0]}, violations=[{viol}], time_ms={self.time_ms:.3f})"
        )
