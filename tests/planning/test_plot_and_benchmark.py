"""The plan plot (a headless smoke run) and the benchmark's result and table."""

from locoman.planning import DiscObstacle
from locoman.planning import benchmark as bench
from locoman.viz import plot_plan


def test_plot_plan_writes_a_png(planner, tmp_path):
    plan = planner.plan((2.0, 0.0, 0.10), obstacles=[DiscObstacle(1.0, 0.0, 0.3)])
    out = plot_plan(plan, tmp_path / "plan.png")
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    unreachable = planner.plan((1.0, 0.0, 3.0))
    assert plot_plan(unreachable, tmp_path / "unreachable.png").stat().st_size > 0


def test_benchmark_result_and_table(monkeypatch):
    monkeypatch.setattr(bench, "SWEEP_DISTANCES", (1.0,))
    monkeypatch.setattr(bench, "SWEEP_DIRECTIONS", 2)
    result = bench.run_benchmark(repeats=1, seed=0)
    assert result["robot"] == "jvrc1"
    assert [t["status"] for t in result["targets"]] == ["reached"] * 6
    for t in result["targets"]:
        assert t["min_ms"] <= t["median_ms"] <= t["max_ms"]
    assert len(result["sweep"]) == 2
    table = bench.format_table(result).splitlines()
    assert table[0] == "planning from scratch on jvrc1, right palm (median of repeats):"
    assert table[2].startswith("  ground ball          (2.07, 0.00, 0.13)")
    assert table[-1].endswith("2/2 reached")
