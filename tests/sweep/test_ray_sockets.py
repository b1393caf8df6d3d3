"""What the sweep's local Ray instance listens on: every socket of the instance's processes
(the driver and everything Ray starts under it) is bound to the loopback interface, and the
API server that Ray starts although the dashboard is off (``dashboard.py``) loads the usage
statistics module alone, without the frontend, on 127.0.0.1 (docs/reliability.md, "Security
of the Ray instance")."""

from __future__ import annotations

import ipaddress
import json
import os
import subprocess
import sys

import pytest

psutil = pytest.importorskip("psutil")

SCRIPT = """
import json, socket
import psutil
from locoman.sweep import engine

engine.connect(None, cpus=1)
try:
    engine.map_fresh(json.dumps, [(1,)])  # a worker of the pool up as well
    me = psutil.Process()
    processes, sockets = [], []
    for p in [me, *me.children(recursive=True)]:
        try:
            cmd = " ".join(p.cmdline())
            bound = p.net_connections(kind="inet")
        except psutil.Error:
            continue
        processes.append(cmd)
        for c in bound:
            if c.status == psutil.CONN_LISTEN or c.type == socket.SOCK_DGRAM:
                sockets.append([cmd[:160], c.laddr.ip, c.laddr.port])
    print(json.dumps({"processes": processes, "sockets": sockets}))
finally:
    engine.disconnect()
"""


def _loopback(ip: str) -> bool:
    address = ipaddress.ip_address(ip.split("%")[0])
    mapped = getattr(address, "ipv4_mapped", None)
    return (mapped or address).is_loopback


def test_the_local_instance_listens_on_the_loopback_interface_only():
    env = {**os.environ, "OMP_NUM_THREADS": "1"}
    env.pop("RAY_ADDRESS", None)
    done = subprocess.run(
        [sys.executable, "-c", SCRIPT], env=env, capture_output=True, text=True, timeout=300
    )
    assert done.returncode == 0, done.stderr[-2000:]
    seen = json.loads(done.stdout.strip().splitlines()[-1])
    processes, sockets = seen["processes"], seen["sockets"]
    assert any("gcs_server" in p for p in processes) and any("raylet" in p for p in processes)
    gcs = [s for s in sockets if "gcs_server" in s[0]]
    assert gcs, "the GCS listens on no port: the sockets were not seen"
    exposed = [s for s in sockets if not _loopback(s[1])]
    assert not exposed, f"listening beyond the loopback interface: {exposed}"
    api = [p for p in processes if "dashboard/dashboard.py" in p]
    assert len(api) == 1, "Ray 2.61 starts its API server with the dashboard off"
    assert "--host=127.0.0.1" in api[0] and "--disable-frontend" in api[0]
    assert "--modules-to-load=UsageStatsHead" in api[0]
