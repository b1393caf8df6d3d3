"""Loops compiled by numba on their first call, so that importing locoman does not import numba.

``@compiled`` on a module-level function of numbers and numpy arrays: the first call imports
numba (0.5 to 0.9 s on this machine), compiles the function or loads it from numba's on-disk
cache (``cache=True``: compiled once per machine), and every call runs the compiled code.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import Any, ParamSpec, TypeVar

P = ParamSpec("P")
R = TypeVar("R")


def compiled(fn: Callable[P, R]) -> Callable[P, R]:
    """``fn`` compiled by ``numba.njit(cache=True)`` when it is first called."""
    kernel: Any = None

    @functools.wraps(fn)
    def call(*args: P.args, **kwargs: P.kwargs) -> R:
        nonlocal kernel
        if kernel is None:
            import numba  # here, not at import: most commands never call a compiled loop

            kernel = numba.njit(cache=True)(fn)
        result: R = kernel(*args, **kwargs)
        return result

    return call
