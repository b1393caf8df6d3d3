"""The `robot` command and `--robot`: exit codes, one-line errors, the files written."""

import json
import subprocess
import sys
import tomllib
from pathlib import Path

from locoman.robots import load_description


def _locoman(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "locoman.cli", *args], capture_output=True, text=True, cwd=cwd
    )


def test_robot_init_writes_a_profile_that_check_accepts(tmp_path):
    urdf = load_description("jvrc1").resolve_urdf()
    out = tmp_path / "mine.toml"
    r = _locoman("robot", "init", str(urdf), "--name", "mine", "--out", str(out))
    assert r.returncode == 0, r.stderr
    assert "found:" in r.stdout and "check:" in r.stdout and f"wrote {out}" in r.stdout
    assert tomllib.loads(out.read_text())["name"] == "mine"
    png = tmp_path / "mine.png"
    r = _locoman("robot", "check", str(out), "--png", str(png))
    assert r.returncode == 0, r.stdout + r.stderr
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "problem" not in r.stdout


def test_robot_check_reports_a_broken_profile_and_fails(tmp_path):
    text = Path(load_description("jvrc1").source).read_text()
    text = text.replace("translation = [0.031, 0.0, -0.108]", "translation = [0.231, 0.0, -0.108]")
    broken = tmp_path / "broken.toml"
    broken.write_text(text)
    r = _locoman("robot", "check", str(broken), "--png", str(tmp_path / "b.png"))
    assert r.returncode == 1
    assert "problem: the CoM is" in r.stdout  # the soles moved 0.2 m ahead of the ankles


def test_bad_robot_arguments_are_one_line_and_exit_2(tmp_path):
    for args, says in (
        (["plan", "--target", "1", "0", "1", "--robot", "asimo"], "unknown robot 'asimo'"),
        (["robot", "init", str(tmp_path / "no.urdf")], "does not exist"),
        (["robot", "init", str(load_description().resolve_urdf()), "--out", "x.txt"], "--out"),
        (["bench", "hqp", "--robot", "talos"], "--robot does not apply to `bench hqp`"),
    ):
        r = _locoman(*args, cwd=tmp_path)
        assert r.returncode == 2, (args, r.stderr)
        assert says in r.stderr and len(r.stderr.strip().splitlines()) == 1, r.stderr


def test_plan_json_names_the_robot_it_planned_for(tmp_path):
    out = tmp_path / "plan.json"
    r = _locoman(
        "plan", "--robot", "talos", "--target", "0.27", "-0.39", "0.88", "--json", str(out)
    )
    assert r.returncode == 0, r.stderr
    robot = json.loads(out.read_text())["robot"]
    d = load_description("talos")
    assert robot["name"] == "talos"
    assert robot["urdf"] == str(d.resolve_urdf().resolve())
    assert robot["locked"] == {"gripper_left_joint": 0.0, "gripper_right_joint": 0.0}
