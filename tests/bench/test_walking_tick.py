"""Smoke run of the tick-time benchmark (no timing asserted: budgets belong to benchmarks)."""

from __future__ import annotations

from locoman.bench.walking_tick import tick_time_benchmark


def test_benchmark_walks_ten_steps_and_times_every_tick_and_change():
    result = tick_time_benchmark(steps=10)
    assert result.ticks == round((0.6 + 0.8 + 11 * 0.8 - 0.1 + 1.0) / 0.005)
    assert result.changes == 10
    assert 0 < result.median_ms <= result.p99_ms <= result.max_ms
