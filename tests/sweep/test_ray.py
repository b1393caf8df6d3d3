"""`locoman sweep` on Ray for real: 4 kinematic runs on a local instance, and 2 on a head the
test starts (``ray start --head`` on 127.0.0.1 with token authentication, stopped by its
process id), which rejects a client without the token."""

from __future__ import annotations

import json
import os
import secrets
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest

RAY = Path(sys.executable).with_name("ray")
FIELDS = {"index", "seed", "config", "status", "reason", "wall_time", "footsteps_executed"}


def _locoman(*args: str, env: dict[str, str], timeout: float = 240) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "locoman.cli", *args],
        env=env,
        capture_output=True,
        text=True,
        timeout=timeout,
    )


def _env(**extra: str) -> dict[str, str]:
    env = {**os.environ, "OMP_NUM_THREADS": "1", "RAY_USAGE_STATS_ENABLED": "0", **extra}
    env.pop("RAY_ADDRESS", None)
    return env


def _check(out: Path, runs: int) -> dict:
    rows = [json.loads(line) for line in (out / "runs.jsonl").read_text().splitlines()]
    assert sorted(r["index"] for r in rows) == list(range(runs))
    for r in rows:
        assert set(r) >= FIELDS and "trace" not in r
        assert r["status"] in ("success", "failure", "fell")  # none crashed, none hung
    summary = json.loads((out / "summary.json").read_text())
    assert summary["engine"] == "ray" and summary["runs"] == runs
    assert summary["succeeded"] == sum(r["status"] == "success" for r in rows)
    assert (out / "summary.png").stat().st_size > 0 and (out / "summary.md").exists()
    return summary


@pytest.mark.slow
def test_a_sweep_of_four_kinematic_runs_on_a_local_ray_instance(tmp_path):
    done = _locoman(
        "sweep",
        "ball",
        "--runs",
        "4",
        "--cpus",
        "2",
        "--out",
        str(tmp_path),
        env=_env(),
    )
    assert done.returncode in (0, 1), done.stderr
    summary = _check(tmp_path, 4)
    assert summary["cluster"] == {
        "address": "local",
        "nodes": 1,
        "cpus": 2,
        "node_ips": ["127.0.0.1"],
    }
    assert "| 4 |" in done.stdout


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@pytest.mark.slow
def test_a_sweep_joins_a_ray_head_with_token_authentication(tmp_path):
    token = secrets.token_hex(16)
    port = _free_port()
    temp = tempfile.mkdtemp(prefix="ray-", dir="/tmp")  # Ray's socket paths stay short
    head_env = _env(RAY_AUTH_MODE="token", RAY_AUTH_TOKEN=token)
    head = subprocess.Popen(
        [
            str(RAY),
            "start",
            "--head",
            "--block",
            "--node-ip-address=127.0.0.1",
            f"--port={port}",
            "--num-cpus=2",
            "--include-dashboard=false",
            "--disable-usage-stats",
            f"--temp-dir={temp}",
        ],
        env=head_env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    address = f"127.0.0.1:{port}"
    try:
        _wait_for(port)
        refused = _locoman(
            "sweep",
            "ball",
            "--runs",
            "1",
            "--address",
            address,
            "--out",
            str(tmp_path / "refused"),
            env=_env(RAY_AUTH_MODE="token", RAY_AUTH_TOKEN="wrong"),
            timeout=120,
        )
        assert refused.returncode == 2
        assert refused.stderr.strip().splitlines()[-1].startswith("locoman sweep: cannot")
        done = _locoman(
            "sweep",
            "ball",
            "--runs",
            "2",
            "--address",
            address,
            "--out",
            str(tmp_path / "joined"),
            env=head_env,
        )
        assert done.returncode in (0, 1), done.stderr
        summary = _check(tmp_path / "joined", 2)
        assert summary["cluster"]["address"] == address and summary["cluster"]["cpus"] == 2
    finally:
        os.killpg(head.pid, signal.SIGTERM)  # the head and the processes it started
        head.wait(timeout=60)
        shutil.rmtree(temp, ignore_errors=True)


def _wait_for(port: int, timeout: float = 60.0) -> None:
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        with socket.socket() as s:
            if s.connect_ex(("127.0.0.1", port)) == 0:
                return
        time.sleep(0.5)
    raise TimeoutError(f"no Ray head on port {port} after {timeout:g} s")
