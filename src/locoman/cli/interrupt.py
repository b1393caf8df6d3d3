"""Ctrl-C: the first SIGINT stops the command (a `KeyboardInterrupt` where it is), later ones
are ignored while it cleans up (renderer, simulator, temporary files); the command then exits
130 with the one line of `Activity.interrupted`."""

from __future__ import annotations

import signal
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from types import FrameType


@dataclass
class Activity:
    """What a command is doing, for the line printed when it is interrupted.

    Attributes:
        command: e.g. ``"run ball"``.
        doing: what is under way (``"planning"``, ``"the run"``, ...).
        sim_time: the simulated time reached [s] (None outside a simulation).
        outputs: the files the command was asked to write.
        written: those already written (complete) when it was interrupted.
    """

    command: str
    doing: str = ""
    sim_time: float | None = None
    outputs: list[Path] = field(default_factory=list)
    written: list[Path] = field(default_factory=list)

    def interrupted(self) -> str:
        """One line: what was interrupted, when, which files were written or left alone."""
        what = f"interrupted {self.doing}" if self.doing else "interrupted"
        if self.sim_time is not None:
            what += f" at t = {self.sim_time:.2f} s simulated"
        written = [str(p) for p in self.written]
        kept = [str(p) for p in self.outputs if p not in self.written]
        files = f"wrote {', '.join(written)}" if written else "no file written"
        if kept:
            files += f"; {', '.join(kept)} left as they were"
        return f"locoman {self.command}: {what}; {files}"


@contextmanager
def sigint_once() -> Iterator[None]:
    """Within the block, the first SIGINT raises `KeyboardInterrupt` and the next ones are
    ignored; on exit the previous handler is restored, or, after an interrupt, SIGINT stays
    ignored (the process is about to exit 130: a late Ctrl-C must not turn that into a
    traceback). Main thread only, else a no-op."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    seen: list[int] = []

    def handle(signum: int, frame: FrameType | None) -> None:
        if not seen:
            seen.append(signum)
            raise KeyboardInterrupt

    previous = signal.signal(signal.SIGINT, handle)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, signal.SIG_IGN if seen else previous)
