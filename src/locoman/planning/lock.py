"""Locked links: the footprints the feet are already moving to do not move."""

from __future__ import annotations

import numpy as np

from locoman.errors import InvalidInput
from locoman.tasks import AugmentedState, BoundTask


class LockedLinksTask(BoundTask):
    """Bound task: the first ``count`` virtual links keep their values (a zero step).

    Args:
        count: number of locked links (footprints 1..count do not move).
    """

    name = "locked_links"

    def __init__(self, count: int):
        self.count = 0
        self.set_target(count)

    def set_target(self, target: int) -> None:
        """Set the number of locked links (an integer >= 0)."""
        if not (isinstance(target, int) and target >= 0):
            raise InvalidInput(f"the locked link count must be an integer >= 0, got {target!r}")
        self.count = target

    def indices(self, state: AugmentedState) -> np.ndarray:
        return state.nv + np.arange(min(3 * self.count, state.chain.size))

    def error(self, state: AugmentedState) -> np.ndarray:
        return np.asarray(state.chain[: self.indices(state).size], dtype=float)

    def limits(self, state: AugmentedState, m: int) -> tuple[np.ndarray, np.ndarray]:
        f = self.error(state)
        return f, f.copy()

    def _describe(self) -> str:
        return f"first {self.count} links"
