"""Named holders of the controller's joint limits, composed so that the tightest bound wins.

A holder narrows the robot's joint limits for its own reason: the knees kept bent through a
reach (docs/reliability.md class 56), the holding arm kept off its limits through a door's
pull (class 75). Each holds its own interval per joint; the limits the law applies are their
intersection (each joint's highest lower bound and lowest upper bound, the robot's where no
holder narrows it), so adding one never widens what another holds, and releasing one gives
back exactly what the others hold. (Before, each set the law's whole limit set and the last
one called overwrote the other's, its release gave the robot's limits back to both.)
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

import numpy as np

from locoman.errors import InvalidInput

Bounds = tuple[np.ndarray, np.ndarray]
"""(lower, upper), each (n,) [rad]."""


class LimitHolders:
    """The joint limits ``lower``, ``upper`` (n,) [rad] narrowed by named holders.

    Args:
        lower, upper: the robot's joint limits (n,) [rad].
        names: the joints' names (n,), for messages.
    """

    def __init__(self, lower: np.ndarray, upper: np.ndarray, names: Sequence[str]):
        self.lower = np.array(lower, dtype=float)
        self.upper = np.array(upper, dtype=float)
        if self.lower.shape != self.upper.shape or len(names) != self.lower.size:
            raise InvalidInput("joint limits need one lower and one upper bound per joint name")
        self.names = tuple(names)
        self._held: dict[str, Bounds] = {}

    @property
    def holders(self) -> tuple[str, ...]:
        """The names of the holders in force, in the order they were first held."""
        return tuple(self._held)

    def hold(self, holder: str, bounds: Sequence[Bounds]) -> None:
        """Hold the joints in the widest of ``bounds`` (each (lower, upper), (n,) [rad]: one
        per configuration the holder keeps inside) under the name ``holder``, in place of
        what that name held; none: release it. Raises `InvalidInput` where this leaves a
        joint no room with what the other holders hold."""
        if not bounds:
            self.release(holder)
            return
        lower = np.min([np.asarray(low, dtype=float) for low, _ in bounds], axis=0)
        upper = np.max([np.asarray(up, dtype=float) for _, up in bounds], axis=0)
        if lower.shape != self.lower.shape or upper.shape != self.upper.shape:
            raise InvalidInput(
                f"holder {holder!r}: joint limits must be two arrays of {self.lower.size} values"
            )
        others = {name: held for name, held in self._held.items() if name != holder}
        low, up = _intersection(self.lower, self.upper, others.values())
        crossed = np.flatnonzero(np.maximum(low, lower) > np.minimum(up, upper))
        if crossed.size:
            j = int(crossed[0])
            raise InvalidInput(
                f"holder {holder!r} keeps {self.names[j]} in [{lower[j]:.4g}, {upper[j]:.4g}] "
                f"rad, outside [{low[j]:.4g}, {up[j]:.4g}] rad held by "
                f"{', '.join(repr(name) for name in others)}"
            )
        self._held[holder] = (lower, upper)

    def release(self, holder: str) -> None:
        """Stop holding ``holder``'s limits (nothing when it holds none)."""
        self._held.pop(holder, None)

    def limits(self) -> Bounds:
        """The composed limits (lower, upper), each (n,) [rad]: the tightest of every
        holder's and the robot's."""
        return _intersection(self.lower, self.upper, self._held.values())

    def __repr__(self) -> str:
        return f"LimitHolders({self.lower.size} joints, holders={list(self._held)})"


def _intersection(lower: np.ndarray, upper: np.ndarray, held: Iterable[Bounds]) -> Bounds:
    """The intersection of the intervals ``lower``, ``upper`` and each of ``held``."""
    lower, upper = lower.copy(), upper.copy()
    for low, up in held:
        np.maximum(lower, low, out=lower)
        np.minimum(upper, up, out=upper)
    return lower, upper
