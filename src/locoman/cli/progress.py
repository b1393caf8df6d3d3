"""Progress bars on stderr (tqdm), shown only when stderr is a terminal and ``--quiet`` is not
given; otherwise a command prints nothing but its final line."""

from __future__ import annotations

import sys
import time
from typing import Any, TextIO

REFRESH = 0.1
"""[s] of wall time between two redraws of a bar."""


def shown(*, quiet: bool, stream: TextIO | None = None) -> bool:
    """Whether a progress bar goes to ``stream`` (stderr by default)."""
    out = sys.stderr if stream is None else stream
    return not quiet and out.isatty()


class Progress:
    """A bar of ``total`` ``unit`` (None: unknown, no ETA), silent when not `shown`.

    Args:
        desc: what is measured (``"ball run"``, ``"replan"``).
        total: the amount at the end (simulated seconds, trials).
        unit: of the amount.
        quiet: no bar at all.
    """

    def __init__(self, desc: str, *, total: float | None, unit: str, quiet: bool):
        self._bar: Any = None
        self._drawn = 0.0
        if shown(quiet=quiet):
            from tqdm import tqdm

            self._bar = tqdm(
                desc=desc, total=total, unit=unit, file=sys.stderr, leave=False, dynamic_ncols=True
            )

    def set(self, value: float, *, total: float | None = None, **postfix: Any) -> None:
        """Move the bar to ``value`` (and ``total`` when it changed), with ``postfix`` fields."""
        if self._bar is None or time.monotonic() - self._drawn < REFRESH:
            return
        self._drawn = time.monotonic()
        if total is not None and total != self._bar.total:
            self._bar.total = total
        self._bar.n = value
        if postfix:
            self._bar.set_postfix(postfix, refresh=False)
        self._bar.refresh()

    def close(self) -> None:
        """Remove the bar from the terminal."""
        if self._bar is not None:
            self._bar.close()
            self._bar = None

    def __enter__(self) -> Progress:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
