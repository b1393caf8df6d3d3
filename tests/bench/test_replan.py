"""The replanning benchmark: its rows and table (no timing is asserted)."""

import math

from locoman.bench.replan import GOAL_CHANGES, format_table, run_benchmark


def test_benchmark_rows_and_table():
    reports = []
    result = run_benchmark(trials=1, seed=1, progress=lambda done, total: reports.append(done))
    timed = sum(len(rows) for rows in (result["full"], result["frozen"]))
    timed += sum(len(rows) for steps in result["mid_walk"].values() for rows in steps.values())
    assert reports == list(range(1, timed + 1))  # one report per replan timed
    for strategy in ("full", "frozen"):
        rows = result[strategy]
        assert [r["goal_change_m"] for r in rows] == list(GOAL_CHANGES)
        for r in rows:
            assert r["trials"] == 1 and 0.0 <= r["converged"] <= 1.0
            assert r["min_ms"] <= r["avg_ms"] <= r["max_ms"]
            assert 0 < r["cpu_avg_ms"] <= r["cpu_max_ms"]
            assert r["waited_avg_ms"] >= 0 or math.isnan(r["waited_avg_ms"])  # nan off Linux
    assert result["load"] >= 0
    assert set(result["mid_walk"]) == {"1", "3", "5"}
    table = format_table(result)
    assert "Table I" in table and "Table II" in table and "595.1" in table
