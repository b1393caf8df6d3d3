"""The sweep's engine: Ray, on a local instance started here or on an existing cluster.

Each run is a Ray task with ``max_calls=1``: a fresh worker process per run (MuJoCo's
rendering contexts and the solvers' state start clean), one CPU each, BLAS, OpenMP and MKL at
one thread (`THREAD_VARS`, set in the workers' environment before they start). At most one
run per CPU is in flight, so a run's clock (``timeout``) starts about when it does (a fresh
worker takes a second or two to import locoman, counted in it).

The local instance takes the loopback address as its node's address (``ray.init`` turns
``127.0.0.1`` into the machine's address unless ``RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER=0``, which
is set before Ray is imported): measured with ``ss -ltnp``, every listening socket of the
instance (GCS included) is then on 127.0.0.1 (docs/reliability.md). Its dashboard is off and
usage statistics are off (``RAY_USAGE_STATS_ENABLED=0``). Ray starts its API server
(``dashboard.py``) all the same, with the usage-statistics module alone and no frontend: its
host is pinned to 127.0.0.1 too (in a minimal install it listens on no port). Ray 2.61
authenticates every request
with a token (``RAY_AUTH_MODE=token``, its default), generated for a local instance.
``address`` joins an existing head (``ray start --head``): with token authentication, the
token comes from ``RAY_AUTH_TOKEN``, ``RAY_AUTH_TOKEN_PATH`` or ``~/.ray/auth_token`` as Ray
reads them.
"""

from __future__ import annotations

import os
import time
from collections import deque
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import Any

from locoman.errors import InvalidInput
from locoman.sweep.worker import row, run_one

THREAD_VARS = {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}
"""BLAS and OpenMP at one thread in every worker."""

PASSED_VARS = ("PYTHONPATH", "MUJOCO_GL", "PYOPENGL_PLATFORM")
"""The driver's variables the workers get too (where locoman is, how MuJoCo renders)."""

START_ATTEMPTS = 3
"""Starts of a local instance tried before giving up: Ray waits a fixed 30 s for its node to
register, which a loaded machine (load 60 on 2 cores, measured) can exceed."""

STARTUP_TIMEOUT = "timed out during startup"
"""What Ray's error says when the node did not register in time."""

LOOPBACK = "127.0.0.1"
"""The local instance's node address and its API server's host."""

Task = tuple[int, dict[str, Any]]
"""A run to do: its index and its configuration."""


@dataclass(frozen=True)
class Cluster:
    """The Ray cluster a sweep runs on: ``address`` (None: a local instance started here),
    alive ``nodes`` and ``cpus``."""

    address: str | None
    nodes: int
    cpus: int
    node_ips: tuple[str, ...] = ()

    def to_dict(self) -> dict[str, Any]:
        return {
            "address": self.address or "local",
            "nodes": self.nodes,
            "cpus": self.cpus,
            "node_ips": list(self.node_ips),
        }


def connect(address: str | None, *, cpus: int | None = None) -> Cluster:
    """Start a local Ray instance with ``cpus`` CPUs (all when None), or join the head at
    ``address`` (HOST:PORT); `InvalidInput` with Ray's reason if it cannot."""
    os.environ["RAY_USAGE_STATS_ENABLED"] = "0"
    if address is None:
        os.environ.setdefault("RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER", "0")  # loopback node
    import ray

    env = {**THREAD_VARS, **{k: os.environ[k] for k in PASSED_VARS if k in os.environ}}
    common: dict[str, Any] = {
        "runtime_env": {"env_vars": env},
        "logging_level": "ERROR",
        "log_to_driver": False,
    }
    where = "a local Ray instance" if address is None else f"the Ray head at {address}"
    for attempt in range(1, START_ATTEMPTS + 1):
        try:
            if address is None:
                ray.init(
                    num_cpus=cpus,
                    include_dashboard=False,
                    dashboard_host=LOOPBACK,  # the API server Ray starts all the same
                    _node_ip_address=LOOPBACK,
                    **common,
                )
            else:
                ray.init(address=address, **common)
            break
        except Exception as e:  # Ray raises a bare Exception when its node is slow to start
            startup = address is None and STARTUP_TIMEOUT in str(e)
            if not (startup or isinstance(e, ConnectionError | RuntimeError | ValueError)):
                raise
            ray.shutdown()
            if startup and attempt < START_ATTEMPTS:
                continue
            reason = str(e).strip().splitlines()[0] if str(e).strip() else type(e).__name__
            tries = f" ({attempt} attempts)" if attempt > 1 else ""
            raise InvalidInput(f"cannot start or join {where}{tries}: {reason}") from e
    alive = [node for node in ray.nodes() if node.get("Alive")]
    ips = tuple(sorted({str(node.get("NodeManagerAddress")) for node in alive}))
    return Cluster(address, len(alive), int(ray.cluster_resources().get("CPU", 0)), ips)


def disconnect() -> None:
    """Leave the cluster (a local instance stops with it)."""
    import ray

    ray.shutdown()


def map_fresh(function: Callable[..., Any], calls: Iterable[tuple[Any, ...]]) -> list[Any]:
    """``[function(*args) for args in calls]``, each call in a fresh worker process of the
    connected cluster (one CPU each), in order."""
    import ray

    remote = ray.remote(num_cpus=1, max_calls=1)(function)
    return list(ray.get([remote.remote(*args) for args in calls]))


def execute(
    scenario: str,
    tasks: Iterable[Task],
    options: dict[str, Any],
    *,
    slots: int,
    timeout: float | None,
    done: Callable[[dict[str, Any]], None],
) -> None:
    """Run ``tasks``, at most ``slots`` at a time, calling ``done`` with each run's row as it
    finishes; a run over ``timeout`` [s] is cancelled (its worker killed) and recorded as
    ``timeout``, a worker that dies as ``crashed``. On KeyboardInterrupt the runs in flight are
    cancelled and the interrupt goes on."""
    import ray

    remote = ray.remote(num_cpus=1, max_calls=1)(run_one)
    pending = deque(tasks)
    running: dict[Any, tuple[Task, float]] = {}
    try:
        while pending or running:
            while pending and len(running) < slots:
                task = pending.popleft()
                ref = remote.remote(scenario, task[0], task[1], options)
                running[ref] = (task, time.monotonic())
            ready, _ = ray.wait(list(running), num_returns=1, timeout=1.0)
            for ref in ready:
                (index, config), start = running.pop(ref)
                try:
                    done(ray.get(ref))
                except ray.exceptions.RayError as e:  # the worker died: no row of its own
                    reason = str(e).strip().splitlines()[0] if str(e).strip() else type(e).__name__
                    done(row(index, config, "crashed", reason, time.monotonic() - start))
            now = time.monotonic()
            for ref, ((index, config), start) in list(running.items()):
                if timeout is not None and now - start > timeout:
                    ray.cancel(ref, force=True)
                    del running[ref]
                    reason = f"the run took more than {timeout:g} s (cancelled)"
                    done(row(index, config, "timeout", reason, now - start))
    except KeyboardInterrupt:
        for ref in running:
            ray.cancel(ref, force=True)
        raise
