"""One kinematic run of the ground ball at 2 m, shared by the scenario tests; the planning
tests' independent plan check is importable (`independent_check`)."""

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parents[1] / "planning"))

from locoman.scenarios import RunResult, run_scenario


@pytest.fixture(scope="session")
def ball_run() -> RunResult:
    return run_scenario("ball", sim="kinematic")
