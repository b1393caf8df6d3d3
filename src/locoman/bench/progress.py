"""How a benchmark reports its progress: ``progress(done, total)`` after each unit of work (a
trial, a plan, a case), for the bar of ``locoman bench``."""

from __future__ import annotations

from collections.abc import Callable

Report = Callable[[int, int], None]
"""``report(done, total)``: ``done`` of ``total`` units finished."""


class Counter:
    """Counts ``total`` units of work, reporting each to ``report`` (None: silent)."""

    def __init__(self, total: int, report: Report | None):
        self.total = total
        self.done = 0
        self.report = report

    def __call__(self) -> None:
        """One more unit done."""
        self.done += 1
        if self.report is not None:
            self.report(self.done, self.total)
