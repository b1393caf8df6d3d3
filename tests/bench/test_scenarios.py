"""The scenario benchmark: its checks, one real run per process, its table."""

import pytest

from locoman.bench.scenarios import format_table, run_benchmark
from locoman.errors import InvalidInput, UnknownChoice


@pytest.mark.parametrize(
    ("options", "error", "words"),
    [
        ({"scenarios": ("kitchen",)}, UnknownChoice, "kitchen"),
        ({"seeds": -1}, InvalidInput, "seeds"),
        ({"jobs": 0}, InvalidInput, "jobs"),
    ],
)
def test_bad_options_are_named(options, error, words):
    with pytest.raises(error, match=words):
        run_benchmark(**options)


def test_wall_defaults_run_in_a_worker_and_fill_the_table():
    result = run_benchmark(scenarios=("wall",), seeds=0, sim="kinematic")
    (row,) = result["rows"]
    assert row["scenario"] == "wall" and row["placement"] is None
    assert row["options"] == {"perception": "noisy", "replan": "frozen"}
    assert row["success"], row["reason"]
    assert row["steps"] > 0 and row["replans"] >= 1  # the hidden target's sighting replans
    assert row["task_error"] < 0.01
    table = format_table(result)
    assert "| wall | - | yes |" in table
    assert "wall: 1/1 succeeded" in table


def test_every_scenario_has_acceptance_options():
    from locoman.bench.scenarios import ACCEPTANCE
    from locoman.scenarios import SCENARIOS

    assert set(ACCEPTANCE) == set(SCENARIOS)
