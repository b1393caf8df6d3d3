"""The abstract task: a function of the augmented robot with its Jacobian, equality or inequality.

A task has ``m`` rows. An *equality* task drives its ``error`` to zero; an *inequality* task
keeps its ``error`` (then a constraint value, e.g. a distance [m]) inside ``[lower, upper]``.
Linearized at a state, a task gives the rows ``lower - f <= J dx <= upper - f`` of one level of
the hierarchical QP, where ``dx`` is the step of the augmented variable (robot velocity ``v``,
then the chain). A *bound* task has selection rows only and enters the QP as variable bounds.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import Any

import numpy as np

from locoman.errors import InvalidInput
from locoman.hqp import Level
from locoman.tasks.state import AugmentedState


class Task(ABC):
    """A task of the augmented robot.

    Attributes:
        name: short name shown in reports and in the QP levels.
        equality: True when the error must vanish, False for a constraint ``lower <= f <= upper``.
    """

    name: str = "task"
    equality: bool = True

    @abstractmethod
    def error(self, state: AugmentedState) -> np.ndarray:
        """(m,) task value at the state: residual (equality) or constraint value (inequality)."""

    @abstractmethod
    def jacobian(self, state: AugmentedState) -> np.ndarray:
        """(m, state.n) derivative of `error` w.r.t. the augmented step (v, then the chain)."""

    @abstractmethod
    def set_target(self, target: Any) -> None:
        """Change what the task aims at (a point, a posture, a margin...); validates it."""

    def limits(self, state: AugmentedState, m: int) -> tuple[np.ndarray, np.ndarray]:
        """``(lower, upper)`` (m,) of an inequality task's ``m`` values; zeros for equality."""
        return np.zeros(m), np.zeros(m)

    def evaluate(self, state: AugmentedState) -> tuple[np.ndarray, np.ndarray]:
        """``(error, jacobian)`` together (tasks override it to share work between the two)."""
        return self.error(state), self.jacobian(state)

    def step_sides(self, state: AugmentedState, f: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(lower, upper)`` of the step rows ``lower <= J dx <= upper`` from the value ``f``
        at the state: ``-f`` on both sides (equality) or ``limits - f``."""
        if self.equality:
            return -f, -f
        lower, upper = self.limits(state, f.size)
        return lower - f, upper - f

    def rows(self, state: AugmentedState, f: np.ndarray, J: np.ndarray) -> Level:
        """The HQP level (named after the task) of the step ``dx`` from the value ``f`` and
        Jacobian ``J`` at the state (`step_sides`)."""
        return Level(J, *self.step_sides(state, f), name=self.name)

    def linearize(self, state: AugmentedState) -> Level:
        """The level of the step ``dx`` at the state (`evaluate`, then `rows`)."""
        return self.rows(state, *self.evaluate(state))

    def _describe(self) -> str:
        """What the task aims at, for `__repr__` (subclasses override)."""
        return ""

    def __repr__(self) -> str:
        kind = "equality" if self.equality else "inequality"
        extra = self._describe()
        return f"{type(self).__name__}({self.name!r}, {kind}{', ' + extra if extra else ''})"


class BoundTask(Task):
    """An inequality task whose rows select entries of the augmented variable: QP bounds.

    Its value is the selected entries themselves (joint angles, step parameters), so its
    Jacobian is a selection matrix and the planner passes it to the QP as ``lb <= dx <= ub``.
    """

    equality = False

    @abstractmethod
    def indices(self, state: AugmentedState) -> np.ndarray:
        """(m,) columns of the augmented variable that the rows select."""

    def jacobian(self, state: AugmentedState) -> np.ndarray:
        idx = self.indices(state)
        J = np.zeros((idx.size, state.n))
        J[np.arange(idx.size), idx] = 1.0
        return J

    def step_bounds(self, state: AugmentedState) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(indices, lb, ub)``: bounds on the step entries ``dx[indices]``."""
        f = self.error(state)
        lower, upper = self.limits(state, f.size)
        return self.indices(state), lower - f, upper - f


class MinimumTask(Task):
    """An inequality task whose every value must stay above ``minimum`` (a distance, a margin).

    Subclasses set ``minimum`` through `set_target`, with a one-line message on bad input.
    """

    equality = False
    minimum: float = 0.0
    what: str = "minimum"

    def set_target(self, target: float) -> None:
        """Set the lower bound of every value [m] (a finite number >= 0)."""
        if not (isinstance(target, (int, float)) and np.isfinite(target) and target >= 0):
            raise InvalidInput(
                f"{self.what} must be a non-negative number of metres, got {target!r}"
            )
        self.minimum = float(target)

    def limits(self, state: AugmentedState, m: int) -> tuple[np.ndarray, np.ndarray]:
        return np.full(m, self.minimum), np.full(m, np.inf)

    def step_sides(self, state: AugmentedState, f: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(minimum - f, +inf)``: `Task.step_sides` without building the limits."""
        return self.minimum - f, np.full(f.size, np.inf)

    def error(self, state: AugmentedState) -> np.ndarray:
        return self.evaluate(state)[0]

    def jacobian(self, state: AugmentedState) -> np.ndarray:
        return self.evaluate(state)[1]

    @abstractmethod
    def evaluate(self, state: AugmentedState) -> tuple[np.ndarray, np.ndarray]:
        """``(values, jacobian)``: (m,) values and their (m, n) Jacobian."""

    def _describe(self) -> str:
        return f"{self.what}={self.minimum:.3f} m"
