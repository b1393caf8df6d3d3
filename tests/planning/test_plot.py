"""The plan plot (a headless smoke run)."""

from locoman.planning import DiscObstacle
from locoman.viz import plot_plan


def test_plot_plan_writes_a_png(planner, tmp_path):
    plan = planner.plan((2.0, 0.0, 0.10), obstacles=[DiscObstacle(1.0, 0.0, 0.3)])
    out = plot_plan(plan, tmp_path / "plan.png")
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    unreachable = planner.plan((1.0, 0.0, 3.0))
    assert plot_plan(unreachable, tmp_path / "unreachable.png").stat().st_size > 0
