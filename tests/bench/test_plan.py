"""The planning benchmark: its result and table (no timing is asserted)."""

from locoman.bench import plan as bench


def test_benchmark_result_and_table(monkeypatch):
    monkeypatch.setattr(bench, "SWEEP_DISTANCES", (1.0,))
    monkeypatch.setattr(bench, "SWEEP_DIRECTIONS", 2)
    reports = []
    result = bench.run_benchmark(repeats=1, seed=0, progress=lambda *report: reports.append(report))
    assert reports == [(i, 8) for i in range(1, 9)]  # six problems once, then two sweep targets
    assert result["robot"] == "jvrc1"
    assert [t["status"] for t in result["targets"]] == ["reached"] * 6
    for t in result["targets"]:
        assert t["min_ms"] <= t["median_ms"] <= t["max_ms"]
        assert t["cpu_median_ms"] > 0
    assert result["load"] >= 0
    assert len(result["sweep"]) == 2
    table = bench.format_table(result).splitlines()
    assert table[0].startswith("planning from scratch on jvrc1, right palm (median of repeats,")
    assert table[0].endswith(f"load {result['load']:.1f}):")
    assert table[2].startswith("  ground ball          (2.07, 0.00, 0.13)")
    assert table[-1].endswith("2/2 reached")
