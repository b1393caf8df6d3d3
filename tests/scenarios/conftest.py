"""One kinematic run of the ground ball at 2 m, shared by the scenario tests."""

import pytest

from locoman.scenarios import RunResult, run_scenario


@pytest.fixture(scope="session")
def ball_run() -> RunResult:
    return run_scenario("ball", sim="kinematic")
