"""The command line: help for every command, exit code 2 and one line for bad input."""

import subprocess
import sys

import pytest

from locoman.cli import build_parser, main

COMMANDS = [c for c in build_parser()._subparsers._group_actions[0].choices]  # type: ignore[union-attr]


def test_every_command_is_listed():
    assert {"plan", "bench"} <= set(COMMANDS)


@pytest.mark.parametrize("command", COMMANDS)
def test_help_of_every_command(command, capsys):
    with pytest.raises(SystemExit) as info:
        main([command, "--help"])
    assert info.value.code == 0
    out = capsys.readouterr().out
    assert out.startswith(f"usage: locoman {command}")


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (
            ["plan", "--target", "1", "nan", "0.5"],
            "argument --target: 'nan' is not a finite number",
        ),
        (["plan", "--target", "1", "abc", "0.5"], "argument --target: 'abc' is not a number"),
        (["plan", "--target", "1", "0"], "argument --target: expected 3 arguments"),
        (["plan"], "the following arguments are required: --target"),
        (
            ["plan", "--target", "1", "0", "1", "--hand", "middle"],
            "argument --hand: invalid choice: 'middle'",
        ),
        (["fly"], "argument command: invalid choice: 'fly'"),
        (["bench", "warp"], "argument what: invalid choice: 'warp'"),
        (["run", "kitchen"], "argument SCENARIO: invalid choice: 'kitchen'"),
        (["run", "ball", "--placement", "-1"], "argument --placement: '-1' is negative"),
        (["run", "ball", "--seed", "1.5"], "argument --seed: '1.5' is not an integer"),
    ],
)
def test_bad_input_exits_2_with_one_line(argv, message, capsys):
    with pytest.raises(SystemExit) as info:
        main(argv)
    assert info.value.code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1, err
    assert message in err


def test_console_script_runs():
    out = subprocess.run(
        [sys.executable, "-m", "locoman.cli", "--help"], capture_output=True, text=True, check=True
    )
    assert "plan" in out.stdout and "bench" in out.stdout


@pytest.mark.parametrize(
    "argv",
    [
        ["plan", "--target", "1.0", "0.0", "3.0"],
        ["plan", "--target", "50.0", "0.0", "0.8"],
        ["plan", "--target", "1.0", "0.0", "0.8", "--obstacle", "0.0", "0.2", "0.1"],
    ],
)
def test_unreachable_plan_exits_1_with_one_line(argv, capsys, tmp_path):
    path = tmp_path / "plan.json"
    assert main([*argv, "--json", str(path)]) == 1
    err = capsys.readouterr().err
    assert err.startswith("locoman plan: ") and err.count("\n") == 1, err
    assert '"status": "unreachable"' in path.read_text()


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (
            ["run", "door", "--target", "20", "0", "1"],
            "door scenario: --target X must be in [1.2, 2.0] m",
        ),
        (["run", "ball", "--move", "3", "0", "--move-at", "1"], "--move of 3 m is too long"),
    ],
)
def test_scenario_options_out_of_range_exit_2_with_one_line(argv, message, capsys):
    assert main([*argv, "--sim", "kinematic"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1, err
    assert message in err


def test_negative_obstacle_radius_exits_2(capsys):
    assert main(["plan", "--target", "1", "0", "0.8", "--obstacle", "1", "1", "-0.2"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("locoman plan: ") and err.count("\n") == 1, err
