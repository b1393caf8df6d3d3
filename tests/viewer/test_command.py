"""``locoman view`` on the command line: the URL line first, a ``plan:`` line per plan, Ctrl-C
exits 130 with one line; bad input exits 2 with one line and no server."""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import urllib.request
from pathlib import Path

import pytest

from .helpers import free_port

LOCOMAN = [sys.executable, "-m", "locoman.cli"]


def view(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [*LOCOMAN, "view", *args], capture_output=True, text=True, timeout=120, check=False
    )


def test_serves_prints_its_lines_and_exits_130_on_ctrl_c() -> None:
    port = free_port()
    proc = subprocess.Popen(
        [*LOCOMAN, "view", "--port", str(port), "--target", "1.5", "0.3", "0.1"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env={**os.environ, "PYTHONUNBUFFERED": "1"},
    )
    try:
        assert proc.stdout is not None
        first = proc.stdout.readline().strip()
        assert first == f"viewer at http://127.0.0.1:{port}"
        second = proc.stdout.readline().strip()
        assert second.startswith("plan: reached ") and second.endswith(
            " ms target 1.500 0.300 0.100"
        )
        with urllib.request.urlopen(f"http://127.0.0.1:{port}/", timeout=30) as page:
            assert b"<html" in page.read(2000)  # it serves viser's client
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=60)
    finally:
        proc.kill()
    assert proc.returncode == 130
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("locoman view: interrupted serving http")
    assert out.strip() == ""


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--port", "70000"], "--port must be in 0..65535, got 70000"),
        (["--scenario", "kitchen"], "scenario"),
        (["--target", "2", "0", "nan"], "--target must be 3 finite numbers"),
        (["--replay", "/nonexistent/run.json"], "no such file"),
        (["--robot", "atlas"], "unknown robot 'atlas'"),
    ],
)
def test_bad_input_exits_2_with_one_line(args: list[str], message: str) -> None:
    done = view(*(["--port", str(free_port())] if "--port" not in args else []), *args)
    assert done.returncode == 2, done.stderr
    assert len(done.stderr.strip().splitlines()) == 1 and message in done.stderr
    assert done.stdout == ""


def test_a_port_in_use_exits_2(tmp_path: Path) -> None:
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        done = view("--port", str(port))
    assert done.returncode == 2
    assert f"cannot serve on 127.0.0.1:{port}" in done.stderr and done.stdout == ""
