"""``locoman run`` and its plot (the run itself is the shared fixture)."""

import json

import pytest

from locoman import cli
from locoman.viz.run_plot import plot_run


def test_run_writes_the_json_and_the_plot(ball_run, tmp_path, monkeypatch, capsys):
    calls = {}

    def fake_run(name, **options):
        calls.update(options, name=name)
        return ball_run

    monkeypatch.setattr("locoman.scenarios.run_scenario", fake_run)
    out = tmp_path / "ball.json"
    png = tmp_path / "ball.png"
    code = cli.main(
        ["run", "ball", "--sim", "kinematic", "--target", "2", "0", "0.1", "--json", str(out),
         "--plot", str(png)]
    )  # fmt: skip
    assert code == cli.EXIT_OK
    assert calls["name"] == "ball" and calls["sim"] == "kinematic"
    assert list(calls["target"]) == [2.0, 0.0, 0.1]
    assert (calls["move"], calls["move_at"], calls["drift"]) == (None, None, 0.0)
    assert json.loads(out.read_text())["success"] is True
    assert png.stat().st_size > 20_000
    assert "run ball (kinematic): success" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--video", "x.mp4"], "a video needs the mujoco simulator, not kinematic"),
        (["--target", "2", "0", "0.05"], "ball centre z = 0.05 m is below its radius"),
        (["--move", "0", "0.3"], "a move needs both --move DX DY and --move-at T"),
        (["--move-at", "3"], "a move needs both --move DX DY and --move-at T"),
        (["--move", "0", "0.3", "--move-at", "-1"], "--move-at must be >= 0 s, got -1"),
        (["--drift", "-0.01"], "--drift must be in [0, 0.05] m/rad, got -0.01"),
        (["--drift", "0.2"], "--drift must be in [0, 0.05] m/rad, got 0.2"),
        (["--planner-slowdown", "0.5"], "--planner-slowdown must be in [1, 10], got 0.5"),
        (["--planner-slowdown", "10.5"], "--planner-slowdown must be in [1, 10], got 10.5"),
        (["--start-yaw", "3.2"], "start yaw must be in [-pi, pi] rad"),
        (["--start-yaw", "-4"], "start yaw must be in [-pi, pi] rad"),
        (["--target", "0.5", "0.5", "0.1"], "horizontal distance from the robot's start"),
        (["--target", "-2.5", "2.5", "0.1"], "must be in [1.0, 3.0] m, got 3.53553"),
    ],
)
def test_run_refuses_what_it_cannot_do(argv, message, capsys):
    assert cli.main(["run", "ball", "--sim", "kinematic", *argv]) == cli.EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_run_refuses_a_door_start_yaw_beyond_its_measured_range(sign, capsys):
    """The door is measured to work from start yaws within ``DoorScenario.max_start_yaw``
    (docs/reliability.md); beyond, one line, exit 2, before anything runs."""
    from locoman.scenarios.door import DoorScenario

    largest = DoorScenario.max_start_yaw
    assert largest < 3.14  # narrower than the other scenarios' [-pi, pi]
    yaw = f"{sign * (largest + 0.01):.4f}"
    argv = ["run", "door", "--sim", "kinematic", "--start-yaw", yaw]
    assert cli.main(argv) == cli.EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert f"door scenario's start yaw must be in [-{largest:g}, {largest:g}] rad" in err
    assert err.count("\n") == 1


def test_run_passes_the_replanning_options(ball_run, monkeypatch):
    calls = {}

    def fake_run(name, **options):
        calls.update(options)
        return ball_run

    monkeypatch.setattr("locoman.scenarios.run_scenario", fake_run)
    argv = ["run", "ball", "--sim", "kinematic", "--perception", "noisy", "--replan", "frozen",
            "--move", "0", "0.3", "--move-at", "3", "--drift", "0.01", "--seed", "4",
            "--planner-slowdown", "4"]  # fmt: skip
    assert cli.main(argv) == cli.EXIT_OK
    assert calls["planner_slowdown"] == 4.0
    assert (calls["perception"], calls["replan"], calls["seed"]) == ("noisy", "frozen", 4)
    assert (list(calls["move"]), calls["move_at"], calls["drift"]) == ([0.0, 0.3], 3.0, 0.01)


def test_run_refuses_an_unknown_simulator(capsys):
    with pytest.raises(SystemExit) as exit_:
        cli.main(["run", "ball", "--sim", "gazebo"])
    assert exit_.value.code == cli.EXIT_BAD_INPUT
    assert "invalid choice: 'gazebo'" in capsys.readouterr().err


def test_plot_of_a_run(ball_run, tmp_path):
    path = tmp_path / "run.png"
    plot_run(ball_run, path)
    assert path.read_bytes()[:4] == b"\x89PNG"


def test_bench_control_prints_the_table(monkeypatch, capsys, tmp_path):
    canned = {
        "robot": "jvrc1",
        "nv": 38,
        "load": 1.0,
        "control": [
            {"law": law, "motion": "normal", "median_ms": 0.5, "p99_ms": 1.0, "max_ms": 2.0,
             "cpu_median_ms": 0.5, "ticks": 10, "rows": 46, "certified": 1.0, "max_gap": 0.0,
             "median_gap": 0.0}
            for law in ("projected", "hqp")
        ],
        "walking": {"median_ms": 0.05, "p99_ms": 0.1, "max_ms": 0.2, "ticks": 10},
        "budget": {"control_ms": 0.2, "walking_ms": 0.02, "walking_ok": True},
    }  # fmt: skip
    monkeypatch.setattr("locoman.bench.control.run_benchmark", lambda: canned)
    monkeypatch.setattr(
        "locoman.bench.contenders.contender_ticks", lambda robot, kind, motion: None
    )
    monkeypatch.setattr("locoman.bench.contenders._alone", lambda robot: [])
    out = tmp_path / "bench.json"
    assert cli.main(["bench", "control", "--json", str(out)]) == cli.EXIT_OK
    table = capsys.readouterr().out
    assert "normal       projected" in table and "pattern generator" in table
    assert "pink not installed: pink+daqp skipped" in table
    assert json.loads(out.read_text())["budget"]["walking_ok"] is True
