"""Smoke run of the tick-time benchmark (no timing asserted: budgets belong to benchmarks)."""

from __future__ import annotations

import pytest

from locoman.bench.walking_tick import tick_time_benchmark


def test_benchmark_walks_ten_steps_and_times_every_tick_and_change():
    result = tick_time_benchmark(steps=10)
    assert result.ticks == round((0.6 + 0.8 + 11 * 0.8 - 0.1 + 1.0) / 0.005)
    assert result.changes == 10
    assert 0 < result.median_ms <= result.p99_ms <= result.max_ms


def test_walking_bench_plans_the_six_step_walk_and_prints_its_rows():
    from locoman.bench.walking import format_table, run_benchmark

    result = run_benchmark(trials=2)
    # 0.6 s hold + 0.8 s shift, 6 steps and the closing one of 0.8 s less the last DS, the
    # final 1 s, and t = 0
    assert result["walk"]["samples"] == round((0.6 + 0.8 + 7 * 0.8 - 0.1 + 1.0) / 0.005) + 1
    assert result["walk"]["median_ms"] > 0 and result["tick"]["median_ms"] > 0
    table = format_table(result)
    for row in ("walk planned (6 steps", "online tick", "footstep change", "PlaCo, the same"):
        assert row in table


def test_placo_plans_the_same_footsteps_and_supports_on_its_grid():
    """Two starting feet and 7 footsteps: PlaCo's supports alternate single and double (15),
    and its walk lasts locoman's supports rounded to its 0.07 s grid (first and final double
    supports 0.98 s, the single ones 0.7 s, the 6 between 0.07 s)."""
    pytest.importorskip("placo")
    from locoman.bench.walking import walk_plan_times

    placo = walk_plan_times(trials=1)["placo"]
    assert placo["supports"] == 15
    assert placo["duration_s"] == pytest.approx(2 * 0.98 + 7 * 0.7 + 6 * 0.07)
    assert placo["median_ms"] > 0


def test_bench_walking_runs_from_the_command_line_with_trials(monkeypatch, tmp_path, capsys):
    """``--trials`` reaches the walks planned, and the bar's ``progress`` is taken."""
    import json

    from locoman import cli
    from locoman.bench import walking
    from locoman.bench.walking_tick import TickTimes

    ticks = TickTimes(0.01, 0.02, 0.03, 10, 1.0, 2)
    monkeypatch.setattr(walking, "tick_time_benchmark", lambda: ticks)
    out = tmp_path / "walking.json"
    assert cli.main(["bench", "walking", "--trials", "2", "--json", str(out)]) == 0
    assert "walk planned (6 steps" in capsys.readouterr().out
    assert json.loads(out.read_text())["walk"]["trials"] == 2
