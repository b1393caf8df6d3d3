"""Input checks used wherever input enters: each raises `InvalidInput` naming the value.

Foundation floor: imports nothing of locoman but `errors`.
"""

from __future__ import annotations

import math
from numbers import Real

from locoman.errors import InvalidInput


def finite(name: str, value: object, unit: str) -> float:
    """Return ``value`` as a float, or raise if it is not a finite real number."""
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
