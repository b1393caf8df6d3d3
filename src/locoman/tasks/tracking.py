"""Tasks whose target moves along a reference trajectory (the controller's tracking tasks).

For an error ``e(q, t) = s(q) - s*(t)`` the rate is ``de/dt = J v + de/dt|_target``. A controller
that wants ``de/dt = -gain * e`` solves ``J v = -gain * e - de/dt|_target``; `target_rate` gives
the last term, the feedforward of the target's motion.
"""

from __future__ import annotations

from abc import abstractmethod

import numpy as np

from locoman.tasks.base import Task
from locoman.tasks.state import AugmentedState


class TrackingTask(Task):
    """An equality task whose target moves with a known velocity."""

    @abstractmethod
    def target_rate(self, state: AugmentedState) -> np.ndarray:
        """(m,) change rate of `error` due to the target's motion alone, at fixed q."""
