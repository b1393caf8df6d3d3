"""A stopwatch for the calling thread: wall time, its CPU time, and the time it waited for a core.

On a shared machine a thread that is ready to run waits in the scheduler's run queue while
other processes hold the cores: wall time that is neither the code's work nor blocking. Linux
counts that wait per thread (``/proc/thread-self/schedstat``: CPU time, run-queue wait and
timeslices, in ns), so a benchmark can say how much of its wall time the machine's load took.
"""

from __future__ import annotations

import math
import time
from types import TracebackType

SCHEDSTAT = "/proc/thread-self/schedstat"


def run_queue_wait() -> float:
    """The calling thread's run-queue wait so far [s]; nan where the kernel does not count it."""
    try:
        with open(SCHEDSTAT) as f:
            return int(f.read().split()[1]) * 1e-9
    except (OSError, IndexError, ValueError):
        return math.nan


class Stopwatch:
    """``with Stopwatch() as lap:`` times its block; after it, ``lap.wall_ms``, ``lap.cpu_ms``
    (the thread's CPU time) and ``lap.waited_ms`` (its run-queue wait; nan off Linux) [ms]."""

    def __init__(self) -> None:
        self.wall_ms = self.cpu_ms = self.waited_ms = math.nan
        self._start = (0.0, 0.0, 0.0)

    def __enter__(self) -> Stopwatch:
        # the clocks first, the wait last (and the reverse at the end): the kernel counts a wait
        # once the thread runs again, so a preemption between the two reads is then wall time
        # that neither counter has, never a wait counted outside the wall time (read the other
        # way round at load 10, a 30 ms lap's CPU time and wait added up to 34.5 ms)
        wall, cpu = time.perf_counter(), time.thread_time()
        self._start = (wall, cpu, run_queue_wait())
        return self

    def __exit__(
        self,
        kind: type[BaseException] | None,
        error: BaseException | None,
        trace: TracebackType | None,
    ) -> None:
        waited = run_queue_wait()
        wall, cpu = time.perf_counter(), time.thread_time()
        self.wall_ms = (wall - self._start[0]) * 1e3
        self.cpu_ms = (cpu - self._start[1]) * 1e3
        self.waited_ms = (waited - self._start[2]) * 1e3
