"""Each script in examples/ runs headless and produces what it promises."""

import importlib.util
import json
from pathlib import Path

import numpy as np

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def _load(name: str):
    spec = importlib.util.spec_from_file_location(name, EXAMPLES / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_every_example_has_a_smoke_test():
    tested = {
        "hqp_priorities",
        "walk_forward",
        "plan_ball",
        "replan_moving_ball",
        "open_door",
        "catch_balloon",
        "wall_detour",
        "balloon_winds",
    }
    assert {p.stem for p in EXAMPLES.glob("*.py")} == tested


def test_hqp_priorities():
    x = _load("hqp_priorities").main()
    np.testing.assert_allclose(x, [1.0, 0.0, 5.0], atol=1e-8)


def test_walk_forward(tmp_path):
    png = _load("walk_forward").main(str(tmp_path))
    assert png.stat().st_size > 10_000


def test_plan_ball(tmp_path):
    path = _load("plan_ball").main(str(tmp_path))
    plan = json.loads(path.read_text())
    assert plan["status"] == "reached"
    assert plan["hand_error"] <= 0.005
    assert (tmp_path / "plan_ball.png").stat().st_size > 10_000


def test_replan_moving_ball(tmp_path):
    result = _load("replan_moving_ball").main(str(tmp_path))
    assert result.success and result.task_error <= 0.01
    assert any(r.reason == "target moved" and r.accepted for r in result.replans)
    saved = json.loads((tmp_path / "replan_moving_ball.json").read_text())
    assert saved["grasp_point"][1] > 0.25  # the ball's new place, 0.3 m to the left
    assert (tmp_path / "replan_moving_ball.png").stat().st_size > 10_000


def test_open_door():
    result = _load("open_door").main()
    assert result.success and result.measured["door_angle_deg"] >= 45.0


def test_catch_balloon(tmp_path):
    result = _load("catch_balloon").main(str(tmp_path))
    assert result.success and result.measured["catch_error"] <= 0.05
    assert any(r.reason == "target moved" for r in result.replans)
    saved = json.loads((tmp_path / "catch_balloon.json").read_text())
    assert saved["scenario"] == "balloon" and saved["grasp_point"][1] > 0.25  # drifted left
    assert (tmp_path / "catch_balloon.png").stat().st_size > 10_000


def test_wall_detour():
    alone, guided, result = _load("wall_detour").main()
    assert alone.status == "unreachable" and guided.reached  # the local minimum, then around
    assert result.success, result.reason


def test_balloon_winds():
    (row,) = _load("balloon_winds").main([0.07], directions=("left",))
    assert row["in_reach"] and row["success"] and not row["fell"], row
