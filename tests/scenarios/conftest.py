"""One kinematic run of the ground ball at 2 m, shared by the scenario tests, with the ticks
its observer saw; the planning tests' independent plan check is importable
(`independent_check`)."""

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parents[1] / "planning"))

from locoman.scenarios import RunResult, Tick, run_scenario


class Ticks:
    """An observer (`locoman.scenarios.Observer`) keeping the time and landing of each tick."""

    def __init__(self) -> None:
        self.t: list[float] = []
        self.landed: list[int] = []

    def on_tick(self, tick: Tick) -> None:
        self.t.append(tick.t)
        if tick.landing is not None:
            self.landed.append(tick.landing.index)


@pytest.fixture(scope="session")
def observed_ball_run() -> tuple[RunResult, Ticks]:
    ticks = Ticks()
    return run_scenario("ball", sim="kinematic", observers=[ticks]), ticks


@pytest.fixture(scope="session")
def ball_run(observed_ball_run) -> RunResult:
    return observed_ball_run[0]
