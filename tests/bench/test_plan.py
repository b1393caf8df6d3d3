"""The planning benchmark: its result and table (no timing is asserted)."""

from locoman.bench import plan as bench


def test_benchmark_result_and_table(monkeypatch):
    monkeypatch.setattr(bench, "SWEEP_DISTANCES", (1.0,))
    monkeypatch.setattr(bench, "SWEEP_DIRECTIONS", 2)
    reports = []
    result = bench.run_benchmark(repeats=1, seed=0, progress=lambda *report: reports.append(report))
    assert reports == [(1, 3), (2, 3), (3, 3)]  # the ball once, then two sweep targets
    assert result["ball"]["status"] == "reached"
    assert result["ball"]["min_ms"] <= result["ball"]["median_ms"] <= result["ball"]["max_ms"]
    assert len(result["sweep"]) == 2
    table = bench.format_table(result)
    assert table.startswith("planning from scratch, right palm -> ball at (2.00, 0.00, 0.10) m")
    assert table.splitlines()[-1].endswith("2/2 reached")
