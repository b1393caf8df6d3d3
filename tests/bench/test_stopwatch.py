"""The benchmarks' stopwatch: wall time is the thread's CPU time, its wait for a core, and sleep."""

import math
import sys
import time

import pytest

from locoman.bench.stopwatch import Stopwatch, run_queue_wait

linux = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="schedstat is Linux's")


@linux
def test_a_busy_thread_is_either_running_or_waiting_for_a_core():
    """A 30 ms busy loop never sleeps: its wall time is its CPU time plus its run-queue wait
    (the kernel's counters, whatever the machine's load), to the clocks' resolution. Under a
    hypervisor a lap can also lose time that no per-thread counter sees (the vCPU's steal time,
    `/proc/stat`'s 8th column, seen on this project's machines): the counters never add up to
    more than the wall time, and they add up to it on at least one of five laps."""
    gaps = []
    for _ in range(5):
        with Stopwatch() as lap:
            end = time.perf_counter() + 0.03
            while time.perf_counter() < end:
                pass
        assert lap.wall_ms >= 30.0
        assert lap.cpu_ms > 0 and lap.waited_ms >= 0
        assert lap.cpu_ms + lap.waited_ms <= lap.wall_ms + 0.5
        gaps.append(lap.wall_ms - lap.cpu_ms - lap.waited_ms)
    assert min(abs(gap) for gap in gaps) <= 0.5, gaps


@linux
def test_a_sleeping_thread_neither_runs_nor_waits():
    """20 ms of sleep: wall time, no CPU time to speak of, and not counted as a wait for a core."""
    with Stopwatch() as lap:
        time.sleep(0.02)
    assert lap.wall_ms >= 20.0
    assert lap.cpu_ms + lap.waited_ms < lap.wall_ms - 15.0


def test_the_wait_is_nan_where_the_kernel_does_not_count_it(monkeypatch):
    """No schedstat file (not Linux, or a kernel without it): nan, not an error."""
    monkeypatch.setattr("locoman.bench.stopwatch.SCHEDSTAT", "/nonexistent/schedstat")
    assert math.isnan(run_queue_wait())
    with Stopwatch() as lap:
        pass
    assert math.isnan(lap.waited_ms) and lap.wall_ms >= 0


def test_a_preemption_as_the_lap_starts_or_ends_is_never_a_wait_outside_the_wall_time(
    monkeypatch,
):
    """The kernel counts a wait once the thread runs again: a thread preempted for 5 ms between
    the stopwatch's first and second read (at the start, then at the end) must not count that
    wait in a lap whose wall time missed it (read the wait before the clocks at the start, a
    30 ms lap at load 10 counted 34.5 ms of CPU time and wait)."""
    clock = {"wall": 0.0, "cpu": 0.0, "wait": 0.0, "reads": 0}

    def read(name):
        def value():
            clock["reads"] += 1
            now = clock[name]
            if clock["reads"] in (1, 4):  # preempted after the first read, at start and end
                clock["wall"] += 0.005
                clock["wait"] += 0.005
            return now

        return value

    monkeypatch.setattr("locoman.bench.stopwatch.time.perf_counter", read("wall"))
    monkeypatch.setattr("locoman.bench.stopwatch.time.thread_time", read("cpu"))
    monkeypatch.setattr("locoman.bench.stopwatch.run_queue_wait", read("wait"))
    with Stopwatch() as lap:
        clock["wall"] += 0.030  # 30 ms of work
        clock["cpu"] += 0.030
    assert lap.cpu_ms + lap.waited_ms <= lap.wall_ms + 1e-9
