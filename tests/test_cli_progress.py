"""Progress bars: on stderr only when it is a terminal and --quiet is not given; a run's bar
follows the simulated time toward the expected end."""

import fcntl
import io
import os
import pty
import select
import struct
import sys
import termios
from dataclasses import dataclass, field

import pytest

from locoman.cli.interrupt import Activity
from locoman.cli.progress import Progress, RunProgress
from locoman.walking.timing import StepTiming


@pytest.fixture
def terminal(monkeypatch):
    """A function that puts stderr on a pseudo-terminal (call it in the test: pytest's capture
    sets stderr again after the fixtures) and returns a function reading what was written."""
    master, slave = pty.openpty()
    fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", 24, 100, 0, 0))  # 100 columns
    stream = os.fdopen(slave, "w", buffering=1)

    def read() -> str:
        stream.flush()
        ready, _, _ = select.select([master], [], [], 2.0)
        return os.read(master, 65536).decode(errors="replace") if ready else ""

    def attach():
        monkeypatch.setattr(sys, "stderr", stream)
        return read

    yield attach
    stream.close()
    os.close(master)


@pytest.mark.parametrize("quiet", [False, True])
def test_a_bar_is_drawn_on_a_terminal_unless_quiet(terminal, quiet, monkeypatch):
    monkeypatch.setattr("locoman.cli.progress.REFRESH", 0.0)
    terminal = terminal()
    with Progress("replan", total=20, unit="trial", quiet=quiet) as bar:
        bar.set(5)
        drawn = terminal() if not quiet else ""
    if quiet:
        sys.stderr.write("end\n")
        assert terminal().strip() == "end"
    else:
        assert "replan" in drawn and "5/20" in drawn


def test_no_bar_when_stderr_is_not_a_terminal(monkeypatch):
    stream = io.StringIO()
    monkeypatch.setattr(sys, "stderr", stream)
    with Progress("replan", total=20, unit="trial", quiet=False) as bar:
        bar.set(5)
    assert stream.getvalue() == ""


@dataclass
class FakeGenerator:
    remaining_steps: tuple
    timing: StepTiming = field(default_factory=StepTiming)


@dataclass
class FakeReference:
    footprints: tuple
    generator: FakeGenerator | None


@dataclass
class FakeTick:
    t: float
    reference: FakeReference
    landing: object = None


def test_run_progress_follows_time_steps_and_plan_updates():
    activity = Activity(command="run")
    timing = StepTiming()
    progress = RunProgress(activity, desc="ball run", reach_duration=3.0, quiet=True)
    plan_a, plan_b = ("l0", "r0", "l1", "r1"), ("l0", "r0", "l1", "r1x")
    ticks = [
        FakeTick(0.0, FakeReference(plan_a, FakeGenerator(("l1", "r1")))),
        FakeTick(0.8, FakeReference(plan_a, FakeGenerator(("r1",))), landing="l1"),
        FakeTick(0.9, FakeReference(plan_b, FakeGenerator(("r1x",)))),  # a replan took effect
        FakeTick(1.6, FakeReference(plan_b, FakeGenerator(())), landing="r1x"),
        FakeTick(2.0, FakeReference(plan_b, None)),  # the reach: no generator
    ]
    period = timing.single_support + timing.double_support
    for tick in ticks[:1]:
        progress.on_tick(tick)
    assert progress.expected_end == pytest.approx(2 * period + timing.final_double_support + 3.0)
    for tick in ticks[1:]:
        progress.on_tick(tick)
    assert activity.sim_time == 2.0
    assert (progress.steps, progress.updates) == (2, 1)
    assert progress.expected_end == pytest.approx(1.6 + timing.final_double_support + 3.0)
