"""The command line's contract (docs/cli.md), one row per case of issue 15: exit codes 0, 1, 2
and 130, one line on stderr of at most 200 characters, outputs checked before any work and
written as a set, Ctrl-C on a real ``locoman run``."""

from __future__ import annotations

import importlib
import inspect
import json
import os
import re
import signal
import subprocess
import sys
import time
from dataclasses import dataclass, field
from types import SimpleNamespace

import pytest

from locoman import cli
from locoman.cli.bench import BENCHMARKS

OLD = "a previous run's file\n"


@dataclass(frozen=True)
class Row:
    """``argv`` (``{tmp}`` is the test's directory) exits ``code`` with one stderr line holding
    every string of ``says``; ``work``: whether the command may start its work; ``absent``:
    files (under ``tmp``) that must not exist afterwards; ``extra``: files made beforehand (name
    to text)."""

    argv: tuple[str, ...]
    code: int
    says: tuple[str, ...] = ()
    work: bool = False
    absent: tuple[str, ...] = ()
    extra: dict = field(default_factory=dict)


SPEED = ("--move-speed", "2")
ROWS = {
    "plan --json into /proc": Row(
        ("plan", "--target", "2", "0", "0.1", "--json", "/proc/x.json"),
        2,
        ("--json /proc/x.json", "cannot write in the directory /proc"),
    ),
    "plan --json a directory": Row(
        ("plan", "--target", "2", "0", "0.1", "--json", "{tmp}"),
        2,
        ("is a directory", "give a file name in it (.json)"),
    ),
    "run --json into /proc": Row(
        ("run", "ball", "--sim", "kinematic", "--json", "/proc/x.json"),
        2,
        ("--json /proc/x.json", "cannot write"),
    ),
    "plan --plot of an unknown format, --json not left behind": Row(
        (
            "plan",
            "--target",
            "2",
            "0",
            "0.1",
            "--json",
            "{tmp}/new/p.json",
            "--plot",
            "{tmp}/p.xyz",
        ),
        2,
        ("--plot", "'.xyz' is not a supported format", ".png", ".pdf", ".svg"),
        absent=("new", "p.xyz"),  # not even the directory of --json
    ),
    "--json under a file": Row(
        ("plan", "--target", "2", "0", "0.1", "--json", "{tmp}/afile/p.json"),
        2,
        ("afile is a file, not a directory",),
        extra={"afile": ""},
    ),
    "run --plot of an unknown format": Row(
        ("run", "ball", "--sim", "kinematic", "--plot", "{tmp}/b.xyz"),
        2,
        ("--plot", "'.xyz' is not a supported format", ".png"),
    ),
    "run --video of an unknown format": Row(
        ("run", "ball", "--video", "{tmp}/x.xyz"), 2, ("--video", "use .mp4")
    ),
    "plan --json ''": Row(
        ("plan", "--target", "2", "0", "0.1", "--json", ""), 2, ("--json needs a file name",)
    ),
    "bench --json into /proc": Row(
        ("bench", "hqp", "--json", "/proc/x.json"), 2, ("--json /proc/x.json",)
    ),
    "bench --trials 0": Row(("bench", "replan", "--trials", "0"), 2, ("0 is not in [1, 1000]",)),
    "bench --trials -5": Row(("bench", "replan", "--trials", "-5"), 2, ("-5 is not in [1, 1000]",)),
    "bench --trials 1000000": Row(
        ("bench", "replan", "--trials", "1000000"), 2, ("1000000 is not in [1, 1000]",)
    ),
    "bench --trials on a benchmark that does not repeat": Row(
        ("bench", "control", "--trials", "5"),
        2,
        ("--trials does not apply to `bench control`", "hqp, perception, plan, replan"),
    ),
    "plan below the ground": Row(
        ("plan", "--target", "2", "0", "-0.5"), 2, ("--target Z = -0.5 m is below the ground",)
    ),
    "run wall far away names --target": Row(
        ("run", "wall", "--sim", "kinematic", "--target", "20", "0", "0.1"),
        2,
        ("(--target) X", "must be in [1.675, 2.575] m, got 20"),
        work=True,  # the scenario checks its range before its simulator starts
    ),
    "run balloon --wind beyond any run": Row(
        (
            "run",
            "balloon",
            "--sim",
            "kinematic",
            "--wind",
            "0.5",
            "0",
            "0.3",
            "--wind",
            "75",
            "0",
            "0",
        ),
        2,
        ("--wind 75 s is too late", "60 s"),
    ),
    "run ball --move-at beyond any run": Row(
        ("run", "ball", "--sim", "kinematic", "--move", "0", "0.3", "--move-at", "100"),
        2,
        ("--move-at 100 s is too late", "60 s"),
    ),
    "run ball --move-speed beyond the envelope": Row(
        ("run", "ball", "--sim", "kinematic", "--move", "0", "0.3", "--move-at", "3", *SPEED),
        2,
        ("--move-speed must be in [0.1, 1] m/s, got 2",),
        work=True,  # the move is checked before the simulator starts
    ),
    "run ball --move-speed without a move": Row(
        ("run", "ball", "--sim", "kinematic", "--move-speed", "0.3"),
        2,
        ("--move-speed needs a move",),
        work=True,
    ),
    "10000 stray arguments": Row(
        ("plan", "--target", "1", "0", "0.5", *(str(i) for i in range(1, 10001))),
        2,
        ("unrecognized arguments: 1 2 3 4 5 ... (10000 in all)",),
    ),
    "unknown command": Row(("fly",), 2, ("invalid choice: 'fly'",)),
}


@pytest.fixture
def no_work(monkeypatch):
    """Every command's work replaced by a failure: a row that reaches it checked too late."""

    def work(*args, **kwargs):
        raise AssertionError("the command started its work")

    monkeypatch.setattr("locoman.scenarios.run_scenario", work)
    monkeypatch.setattr("locoman.planning.FootstepPlanner.plan", work)
    for module in ("hqp", "control"):
        bench = BENCHMARKS[module].module
        monkeypatch.setattr(f"{bench}.run_benchmark", work)


def _invoke(argv, capsys) -> tuple[int, str, str]:
    try:
        code = cli.main(list(argv))
    except SystemExit as e:
        code = int(e.code or 0)
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize("name", ROWS)
def test_row(name, tmp_path, capsys, request):
    row = ROWS[name]
    if not row.work:
        request.getfixturevalue("no_work")
    argv = [a.replace("{tmp}", str(tmp_path)) for a in row.argv]
    for name, text in row.extra.items():
        (tmp_path / name).write_text(text)
    code, _, err = _invoke(argv, capsys)
    assert code == row.code, err
    assert err.count("\n") == 1 and len(err.rstrip("\n")) <= 200, err
    for text in row.says:
        assert text in err, err
    for gone in row.absent:
        assert not (tmp_path / gone).exists()
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")], "a temporary file left"


def test_plan_writes_json_and_plot_into_new_directories(tmp_path, capsys):
    json_path, plot = tmp_path / "a" / "plan.json", tmp_path / "b" / "c" / "plan.png"
    code, out, err = _invoke(
        ["plan", "--target", "1.5", "0", "0.8", "--json", str(json_path), "--plot", str(plot)],
        capsys,
    )
    assert (code, err) == (0, "")
    assert out.startswith("plan reached")
    assert json.loads(json_path.read_text())["status"] == "reached"
    assert plot.read_bytes()[:4] == b"\x89PNG"


def test_unreachable_plan_exits_1_and_writes_its_json(tmp_path, capsys):
    path = tmp_path / "plan.json"
    code, _, err = _invoke(["plan", "--target", "50", "0", "0.8", "--json", str(path)], capsys)
    assert code == 1 and err.startswith("locoman plan: ") and err.count("\n") == 1
    assert json.loads(path.read_text())["status"] == "unreachable"


def test_a_ball_nearer_than_its_range_is_refused_naming_target(capsys):
    code, _, err = _invoke(
        ["run", "ball", "--sim", "kinematic", "--target", "0.05", "0", "0.1"], capsys
    )
    assert code == 2 and err.count("\n") == 1
    assert "(--target X Y) must be in [1.0, 3.0] m, got 0.05" in err


def test_the_balls_footprint_is_named_as_the_ball():
    """A plan's refusal names the ball's disc as the ball (a ball under the start stance,
    possible from Python with the distance range off)."""
    from locoman.planning import FootstepPlanner
    from locoman.robots import Robot
    from locoman.scenarios import BallScenario

    class Anywhere(BallScenario):
        distance_range = None

    scenario = Anywhere(center=(0.05, 0.0, 0.1))
    center = [float(v) for v in scenario.center]
    obstacles = scenario.footprint(center)
    top = [center[0], center[1], center[2] + scenario.radius]
    plan = FootstepPlanner(Robot()).plan(top, obstacles=obstacles)
    assert not plan.reached
    assert "overlaps the ball (--target)" in plan.reason and "obstacle 0" not in plan.reason


def test_a_move_after_the_runs_end_is_refused_and_writes_nothing(tmp_path, capsys, monkeypatch):
    ended = SimpleNamespace(sim_time=11.4, to_dict=dict)
    monkeypatch.setattr("locoman.scenarios.run_scenario", lambda name, **options: ended)
    out = tmp_path / "b.json"
    argv = ["run", "ball", "--sim", "kinematic", "--move", "0", "0.3", "--move-at", "30"]
    code, _, err = _invoke([*argv, "--json", str(out)], capsys)
    assert code == 2 and err.count("\n") == 1
    assert "--move-at 30 s is after the run's end at 11.40 s: it never happened" in err
    assert list(tmp_path.iterdir()) == []


def test_bench_trials_reach_the_benchmark(monkeypatch, capsys):
    seen = {}
    bench = BENCHMARKS["hqp"]
    monkeypatch.setattr(f"{bench.module}.run_benchmark", lambda **o: seen.update(o) or {})
    monkeypatch.setattr(f"{bench.module}.format_table", lambda result: "table")
    code, out, _ = _invoke(["bench", "hqp", "--trials", "5"], capsys)
    assert code == 0 and out == "table\n"
    assert set(seen) == {bench.trials, "progress"} and seen[bench.trials] == 5


@pytest.mark.parametrize("name", [n for n, b in BENCHMARKS.items() if b.trials])
def test_every_repeating_benchmark_takes_trials_and_progress(name):
    bench = BENCHMARKS[name]
    options = inspect.signature(importlib.import_module(bench.module).run_benchmark).parameters
    assert {bench.trials, "progress"} <= set(options)


def test_locoman_alone_prints_the_usage_and_the_commands(capsys):
    code, out, err = _invoke([], capsys)
    assert code == 2 and out == ""
    assert err.startswith("usage: locoman")
    for command in ("plan", "run", "bench"):
        assert f"    {command} " in err


@pytest.mark.parametrize(
    ("command", "shown"),
    [
        ("run", ("--replan {full,frozen,timeout,stop-and-go}", "(default: full)", "[0, 0.05]")),
        ("run", ("(default: mujoco)", "(default: 0)", "at most 1 m", "in [0, 60)")),
        ("plan", ("(default: right)", "Z >= 0")),
        ("bench", ("in [1, 1000]", "(default: 5)")),
    ],
)
def test_help_shows_defaults_and_ranges(command, shown, capsys):
    with pytest.raises(SystemExit):
        cli.main([command, "--help"])
    text = " ".join(capsys.readouterr().out.split())
    for part in shown:
        assert " ".join(part.split()) in text, part


def _locoman(*argv: str, env: dict | None = None, **kwargs) -> subprocess.Popen:
    code = "import sys; from locoman.cli import main; sys.exit(main())"
    return subprocess.Popen(
        [sys.executable, "-c", code, *argv],
        env={**os.environ, **(env or {})},
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        **kwargs,
    )


IMPORTS = """
import sys
from locoman.cli import main
try:
    main(sys.argv[1:])
except SystemExit:
    pass
print(",".join(m for m in ("mujoco", "cv2", "pinocchio") if m in sys.modules))
"""


@pytest.mark.parametrize(
    ("argv", "imported"),
    [(["--help"], ""), (["plan", "--target", "1.5", "0", "0.8"], "pinocchio")],
)
def test_help_and_plan_import_no_renderer_and_ignore_a_bad_mujoco_gl(argv, imported):
    run = subprocess.run(
        [sys.executable, "-c", IMPORTS, *argv],
        env={**os.environ, "MUJOCO_GL": "nonsense"},
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode == 0 and run.stderr == "", run.stderr
    assert run.stdout.splitlines()[-1] == imported, run.stdout


def test_a_bad_mujoco_gl_is_one_line_from_run():
    run = _locoman("run", "ball", env={"MUJOCO_GL": "nonsense"})
    out, err = run.communicate(timeout=300)
    assert run.returncode == 2 and out == ""
    assert err == (
        "locoman run: MUJOCO_GL='nonsense' is not a rendering backend; use egl or osmesa "
        "(headless), glx or glfw (with a display), disable\n"
    )


def test_ctrl_c_during_a_run_exits_130_with_one_line_and_keeps_the_previous_set(tmp_path):
    names = ("b.json", "b.png", "b.mp4")
    for name in names:
        (tmp_path / name).write_text(OLD)
    argv = [
        f"--{kind}={name}"  # relative to the run's directory
        for kind, name in zip(("json", "plot", "video"), names, strict=True)
    ]
    run = _locoman("run", "ball", "--sim", "mujoco", *argv, cwd=tmp_path)
    deadline = time.monotonic() + 240
    while not any(p.stat().st_size for p in tmp_path.glob(".b.*.mp4")):  # frames being written
        assert run.poll() is None, run.communicate()
        assert time.monotonic() < deadline, "the run never started its video"
        time.sleep(0.2)
    run.send_signal(signal.SIGINT)
    time.sleep(0.3)
    if run.poll() is None:
        run.send_signal(signal.SIGINT)  # a second Ctrl-C while it cleans up
    out, err = run.communicate(timeout=120)
    assert run.returncode == 130, err
    assert out == "" and err.count("\n") == 1, err
    assert re.match(r"locoman run: interrupted the ball run at t = \d+\.\d\d s simulated;", err), (
        err
    )
    assert "no file written" in err and "b.json, b.png, b.mp4 left as they were" in err
    for name in names:
        assert (tmp_path / name).read_text() == OLD
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(names)  # no temporary file left
