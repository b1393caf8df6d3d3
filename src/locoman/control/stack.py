"""The stack of tasks: prioritized levels of tasks, each with a gain and an activation.

Each task in the stack asks for its error to decay exponentially, ``de/dt = -gain * e``
(eq. 8-9 of the paper), plus the feedforward of a moving target (`TrackingTask`): its rows of
the step ``v`` (nv,) are ``J v = r = -gain * e - de/dt|_target``. A task being inserted (or
restarted) has an activation ``a`` in (0, 1) and asks for ``J v = a r + (1 - a) J v_prev``, a
blend from what it was doing under the previous step ``v_prev`` (which then still satisfies
the new rows: the joint velocities do not jump) to its own law. A level stacks the rows of its
active tasks; a resolution law (`ResolutionLaw`) turns the levels into ``v``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple, Protocol

import numpy as np

from locoman.errors import InvalidInput
from locoman.tasks.base import Task
from locoman.tasks.state import AugmentedState
from locoman.tasks.tracking import TrackingTask


class LevelRows(NamedTuple):
    """Rows ``J v = rate`` of one priority level (a named tuple: built every tick, cheaply).

    Attributes:
        name: the level's name.
        J: (m, nv) stacked task Jacobians.
        rate: (m,) desired rates of the stacked errors.
    """

    name: str
    J: np.ndarray
    rate: np.ndarray

    @property
    def size(self) -> int:
        """Number of rows m."""
        return int(self.J.shape[0])


class ResolutionLaw(Protocol):
    """Turns prioritized levels into the joint velocity ``v`` (nv,) at ``q``."""

    name: str

    def solve(self, levels: Sequence[LevelRows], q: np.ndarray) -> np.ndarray:
        """``v`` satisfying the levels in priority order (highest first)."""
        ...


class StackTask:
    """A task in the stack.

    Args:
        task: an equality task.
        gain: convergence rate of its error [1/s].
        rows: indices of the task's rows to use (all when None), e.g. the upper body of a
            posture task.
        max_rate: the feedback rate ``-gain * e`` is scaled down to this norm when above it
            [error unit/s] (None: no cap); a large error then closes at a bounded speed.
        weight: the task's rows (``J`` and its rate) are multiplied by this in its level's
            least squares [level unit per task unit]: its share against the level's other tasks.

    Attributes:
        enabled: whether the task is in the stack.
        watched: whether its error is computed while it is not enabled (True by default; the
            controller's hand while it has no target is not: nobody reads that error).
        activation: in [0, 1], the blend of an enabled task: 1 fully in, below while being
            inserted (0: it only keeps doing what it did).
        error: (m,) the (selected) error at the last `rows_at` call.
    """

    def __init__(
        self,
        task: Task,
        *,
        gain: float,
        rows: np.ndarray | None = None,
        max_rate: float | None = None,
        weight: float = 1.0,
    ):
        if not task.equality:
            raise InvalidInput(f"the stack of tasks takes equality tasks; {task!r} is not one")
        if not (np.isfinite(gain) and gain > 0):
            raise InvalidInput(f"gain of {task.name} must be a positive number [1/s], got {gain}")
        if max_rate is not None and not (np.isfinite(max_rate) and max_rate > 0):
            raise InvalidInput(
                f"max_rate of {task.name} must be a positive number or None, got {max_rate}"
            )
        if not (np.isfinite(weight) and weight > 0):
            raise InvalidInput(f"weight of {task.name} must be a positive number, got {weight}")
        self.task = task
        self.gain = float(gain)
        self.weight = float(weight)
        self.max_rate = None if max_rate is None else float(max_rate)
        self.rows = None if rows is None else np.asarray(rows, dtype=int)
        self._select = _selection(self.rows)
        self._tracking = task if isinstance(task, TrackingTask) else None
        self.enabled = True
        self.watched = True
        self.activation = 1.0
        self.error = np.zeros(0)

    @property
    def name(self) -> str:
        """The task's name."""
        return self.task.name

    def evaluate(self, state: AugmentedState) -> tuple[np.ndarray, np.ndarray]:
        """``(error, jacobian)`` of the selected rows at the state; keeps the error."""
        e, J = self.task.evaluate(state)
        if self._select is not None:
            e, J = e[self._select], J[self._select]
        self.error = e
        return e, J

    def rate(
        self, state: AugmentedState, e: np.ndarray, J: np.ndarray, v_prev: np.ndarray
    ) -> np.ndarray:
        """(m,) desired ``J v``: ``r = -gain * e`` (capped at ``max_rate``) minus the target's
        feedforward, blended with ``J v_prev`` while the activation is below 1."""
        rate = -self.gain * e
        if self.max_rate is not None:
            norm = float(np.linalg.norm(rate))
            if norm > self.max_rate:
                rate *= self.max_rate / norm
        if self._tracking is not None:
            feedforward = self._tracking.target_rate(state)
            rate -= feedforward if self._select is None else feedforward[self._select]
        a = self.activation
        return rate if a >= 1.0 else a * rate + (1.0 - a) * (J @ v_prev)

    def __repr__(self) -> str:
        rows = "all rows" if self.rows is None else f"{self.rows.size} rows"
        return (
            f"StackTask({self.task!r}, gain={self.gain:g}/s, {rows}, "
            f"{'enabled' if self.enabled else 'disabled'}, activation={self.activation:.2f})"
        )


@dataclass
class StackLevel:
    """One priority level: tasks whose rows are solved together (least squares)."""

    name: str
    tasks: list[StackTask]

    def rows(self, state: AugmentedState, v_prev: np.ndarray) -> LevelRows:
        """The rows of the enabled tasks at the state, ``v_prev`` the previous step (errors of
        the others are kept too, when `StackTask.watched`)."""
        Js, rates = [], []
        for entry in self.tasks:
            if entry.enabled:
                e, J = entry.evaluate(state)
                rate = entry.rate(state, e, J, v_prev)
                w = entry.weight
                Js.append(J if w == 1.0 else w * J)
                rates.append(rate if w == 1.0 else w * rate)
            elif entry.watched:
                entry.evaluate(state)
        if not Js:
            return LevelRows(self.name, np.zeros((0, state.n)), np.zeros(0))
        if len(Js) == 1:  # no copy
            return LevelRows(self.name, Js[0], rates[0])
        return LevelRows(self.name, np.concatenate(Js), np.concatenate(rates))


def small_norm(e: np.ndarray) -> float:
    """Euclidean norm of a small vector (cheaper than `np.linalg.norm`)."""
    return math.hypot(*e.tolist())


def _selection(rows: np.ndarray | None) -> slice | np.ndarray | None:
    """``rows`` as a slice when they are consecutive (cheaper to apply), else as given."""
    if rows is None or rows.size == 0:
        return rows
    first, last = int(rows[0]), int(rows[-1])
    if np.array_equal(rows, np.arange(first, last + 1)):
        return slice(first, last + 1)
    return rows
