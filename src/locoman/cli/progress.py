"""Progress bars on stderr (tqdm), shown only when stderr is a terminal and ``--quiet`` is not
given; otherwise a command prints nothing but its final line."""

from __future__ import annotations

import math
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


class RunProgress:
    """A run's observer (`locoman.scenarios.Observer`): a bar of simulated time toward the
    expected end (the steps left at the step period, the final double support and the reach),
    with the plan updates (the footprints walked changed: a replan took effect) and the steps
    landed; it also keeps the ``activity``'s simulated time for the Ctrl-C line.

    Args:
        activity: the command's `Activity`.
        desc: the bar's label.
        reach_duration: the reach after the walk [s] (`RunSettings`).
        quiet: no bar (the simulated time is still kept).
    """

    def __init__(self, activity: Any, *, desc: str, reach_duration: float, quiet: bool):
        self.activity = activity
        self.reach_duration = reach_duration
        self.updates = 0
        self.steps = 0
        self._footprints: Any = None
        self.expected_end: float | None = None  # [s] simulated
        self._bar = Progress(f"{desc} [s simulated]", total=None, unit="s", quiet=quiet)

    def on_tick(self, tick: Any) -> None:
        """Follow the period that ``tick`` (`locoman.scenarios.Tick`) ends."""
        self.activity.sim_time = tick.t
        self.steps += tick.landing is not None
        walked = tick.reference.footprints
        if walked and walked is not self._footprints and walked != self._footprints:
            self.updates += self._footprints is not None
            self._footprints = walked
        generator = tick.reference.generator
        if generator is not None:
            timing = generator.timing
            period = timing.single_support + timing.double_support
            left = len(generator.remaining_steps) * period + timing.final_double_support
            self.expected_end = tick.t + left + self.reach_duration
        end = None if self.expected_end is None else max(self.expected_end, tick.t)
        total = None if end is None else math.ceil(end * 10.0) / 10.0  # [s], never below t
        self._bar.set(round(tick.t, 2), total=total, replans=self.updates, steps=self.steps)

    def close(self) -> None:
        """Remove the bar."""
        self._bar.close()

    def __enter__(self) -> RunProgress:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
