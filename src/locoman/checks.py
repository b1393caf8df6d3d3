"""Input checks used wherever input enters: each raises `InvalidInput` naming the value.

Foundation floor: imports nothing of locoman but `errors`.
"""

from __future__ import annotations

import math
from numbers import Real

import numpy as np

from locoman.errors import InvalidInput


def finite(name: str, value: object, unit: str) -> float:
    """Return ``value`` as a float, or raise if it is not a finite real number."""
    if type(value) is float and math.isfinite(value):  # the common case, no ABC check
        return value
    if isinstance(value, bool) or not isinstance(value, Real) or not math.isfinite(value):
        raise InvalidInput(f"{name} must be a finite number {unit}, got {value!r}")
    return float(value)


def positive(name: str, value: object, unit: str) -> float:
    """Return ``value`` as a float, or raise if it is not finite and > 0."""
    number = finite(name, value, unit)
    if number <= 0.0:
        raise InvalidInput(f"{name} must be positive {unit}, got {number!r}")
    return number


def nonnegative(name: str, value: object, unit: str) -> float:
    """Return ``value`` as a float, or raise if it is not finite and >= 0."""
    number = finite(name, value, unit)
    if number < 0.0:
        raise InvalidInput(f"{name} must be >= 0 {unit}, got {number!r}")
    return number


def ticks(name: str, duration: float, dt: float) -> int:
    """Number of samples of period ``dt`` [s] in ``duration`` [s]; raise if not a multiple."""
    count = round(duration / dt)
    if abs(count * dt - duration) > 1e-9 * max(1.0, duration):
        raise InvalidInput(f"{name} ({duration!r} s) must be a multiple of dt ({dt!r} s)")
    return count


def positive_attributes(owner: object, **values: float) -> None:
    """Raise `InvalidInput` naming ``owner``'s attribute unless each value is finite and > 0."""
    for name, value in values.items():
        if not (math.isfinite(value) and value > 0.0):
            raise InvalidInput(f"{type(owner).__name__}.{name} must be > 0, got {value}")


def check_range(what: str, value: float, bounds: tuple[float, float], unit: str = "m") -> None:
    """Raise `InvalidInput` naming ``what`` and its range unless ``value`` is a finite number
    within ``bounds`` (lo, hi) [``unit``]."""
    lo, hi = bounds
    if not (np.isfinite(value) and lo <= value <= hi):
        raise InvalidInput(f"{what} must be in [{lo}, {hi}] {unit}, got {value:g}")


def validate_point(target: object, what: str) -> np.ndarray:
    """``target`` as a (3,) float array; `InvalidInput` naming ``what`` if not 3 finite numbers."""
    try:
        p = np.asarray(target, dtype=float)
    except (TypeError, ValueError) as e:
        raise InvalidInput(f"{what} must be 3 finite numbers [m], got {target!r}") from e
    if p.shape != (3,):
        raise InvalidInput(f"{what} must be 3 finite numbers [m], got shape {p.shape}")
    if not all(map(math.isfinite, p.tolist())):  # cheaper than np.isfinite on 3 numbers
        raise InvalidInput(f"{what} must be 3 finite numbers [m], got {p.tolist()}")
    return p


def validate_vector(value: object, size: int, what: str) -> np.ndarray:
    """``value`` as a (size,) float array; `InvalidInput` naming ``what`` otherwise."""
    try:
        v = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as e:
        raise InvalidInput(f"{what} must be {size} finite numbers, got {value!r}") from e
    if v.shape != (size,) or not np.all(np.isfinite(v)):
        raise InvalidInput(f"{what} must be {size} finite numbers, got {value!r}")
    return v.copy()
