"""Regularization of the virtual links: even strides, feet side by side and parallel."""

from __future__ import annotations

import numpy as np

from locoman.errors import InvalidInput
from locoman.tasks.base import Task
from locoman.tasks.state import AugmentedState


class NominalStepTask(Task):
    """Equality task on the links: ``w (dx_j - dx_j-1)`` for j >= 2, then ``w (dy_j - s_j
    width)`` and ``w dyaw_j`` for every link j [m, rad] (3k - 1 rows).

    ``s_j`` is +1 for a left footprint, -1 for a right one. The strides are asked to be even,
    not short: how far the chain walks is for the hand and the posture to decide. In the lowest
    QP level the task only uses the chain's redundancy: a walk spreads over its steps, the feet
    ``width`` apart and parallel where they can.

    Args:
        width: nominal distance between the two sole centres [m].
        weight: scale of the rows.
    """

    name = "nominal_step"

    def __init__(self, *, width: float, weight: float = 1.0):
        self.width = 0.0
        self.weight = float(weight)
        self.set_target(width)
        self._jacobians: dict[tuple[int, int, float], np.ndarray] = {}

    def set_target(self, target: float) -> None:
        """Set the nominal distance between the sole centres [m] (positive)."""
        if not (np.isfinite(target) and target > 0):
            raise InvalidInput(
                f"nominal step width must be a positive number of metres, got {target}"
            )
        self.width = float(target)

    def error(self, state: AugmentedState) -> np.ndarray:
        signs = np.array([1.0 if s == "left" else -1.0 for s in state.sides[2:]])
        u = state.chain.reshape(-1, 3)
        rows = [np.diff(u[:, 0]), u[:, 1] - signs * self.width, u[:, 2]]
        return self.weight * np.concatenate(rows)

    def jacobian(self, state: AugmentedState) -> np.ndarray:
        """The constant rows of ``k`` links (read-only, kept per ``k``, ``nv`` and weight)."""
        k = state.n_links
        key = (k, state.nv, self.weight)
        cached = self._jacobians.get(key)
        if cached is None:
            J = np.zeros((max(3 * k - 1, 0), 3 * k))
            if k:
                j = np.arange(k - 1)
                J[j, 3 * (j + 1)] = 1.0
                J[j, 3 * j] = -1.0
                links = np.arange(k)
                J[k - 1 + links, 3 * links + 1] = 1.0
                J[2 * k - 1 + links, 3 * links + 2] = 1.0
            cached = state.augment(np.zeros((J.shape[0], state.nv)), self.weight * J)
            cached.flags.writeable = False
            self._jacobians[key] = cached
        return cached

    def _describe(self) -> str:
        return f"width={self.width:.3f} m, weight={self.weight:g}"
