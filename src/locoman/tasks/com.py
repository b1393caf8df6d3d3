"""The whole-body centre of mass tracking a moving target (the pattern generator's CoM)."""

from __future__ import annotations

import numpy as np

from locoman.checks import validate_point, validate_vector
from locoman.tasks.state import AugmentedState
from locoman.tasks.tracking import TrackingTask


class ComTask(TrackingTask):
    """Equality task ``e = p_world_com - p_world_target`` (3 rows: x, y and height) [m].

    Args:
        target: (3,) initial target in the world [m] (the origin when None).
    """

    name = "com"

    def __init__(self, *, target: np.ndarray | None = None):
        self.target = np.zeros(3)
        self.velocity = np.zeros(3)
        if target is not None:
            self.set_target(target)

    def set_target(self, target: np.ndarray, *, velocity: np.ndarray | None = None) -> None:
        """Aim at ``target`` (3,) [m] moving at ``velocity`` (3,) [m/s] (still when None)."""
        point = validate_point(target, "CoM target")
        rate = np.zeros(3) if velocity is None else validate_vector(velocity, 3, "CoM velocity")
        self.set_reference(point, rate)

    def set_reference(self, target: np.ndarray, velocity: np.ndarray) -> None:
        """`set_target` without its checks, for references computed at the control rate by
        trusted generators: target (3,) [m], velocity (3,) [m/s]; kept, not copied."""
        self.target, self.velocity = target, velocity

    def error(self, state: AugmentedState) -> np.ndarray:
        return state.p_world_com - self.target

    def jacobian(self, state: AugmentedState) -> np.ndarray:
        return state.augment(state.J_com)

    def target_rate(self, state: AugmentedState) -> np.ndarray:
        return -self.velocity

    def _describe(self) -> str:
        return f"CoM -> {np.round(self.target, 3).tolist()}"
