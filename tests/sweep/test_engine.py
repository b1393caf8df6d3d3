"""The engine's start of a local Ray instance on a loaded machine (Ray itself replaced)."""

from __future__ import annotations

import re

import pytest

ray = pytest.importorskip("ray")

from locoman.errors import InvalidInput  # noqa: E402
from locoman.sweep import engine  # noqa: E402

SLOW_NODE = Exception(
    "The current node timed out during startup. This could happen because some of the raylet "
    "failed to startup or the GCS has become overloaded."
)


@pytest.fixture()
def fake_ray(monkeypatch):
    """Ray's init raising the queued errors in turn, then succeeding; a one-node cluster."""
    state = {"errors": [], "inits": 0, "shutdowns": 0}

    def init(**kwargs):
        state["inits"] += 1
        if state["errors"]:
            raise state["errors"].pop(0)

    monkeypatch.setattr(ray, "init", init)
    monkeypatch.setattr(
        ray, "shutdown", lambda: state.__setitem__("shutdowns", state["shutdowns"] + 1)
    )
    monkeypatch.setattr(ray, "nodes", lambda: [{"Alive": True, "NodeManagerAddress": "127.0.0.1"}])
    monkeypatch.setattr(ray, "cluster_resources", lambda: {"CPU": 2.0})
    return state


def test_a_node_slow_to_register_is_started_again(fake_ray):
    fake_ray["errors"] = [SLOW_NODE] * (engine.START_ATTEMPTS - 1)
    cluster = engine.connect(None, cpus=2)
    assert cluster.cpus == 2 and cluster.node_ips == ("127.0.0.1",)
    assert fake_ray["inits"] == engine.START_ATTEMPTS
    assert fake_ray["shutdowns"] == engine.START_ATTEMPTS - 1


def test_a_node_that_never_registers_is_one_clear_error(fake_ray):
    fake_ray["errors"] = [SLOW_NODE] * engine.START_ATTEMPTS
    with pytest.raises(InvalidInput) as caught:
        engine.connect(None)
    message = str(caught.value)
    assert "\n" not in message
    assert message.startswith(f"cannot start or join a local Ray instance ({engine.START_ATTEMPTS}")
    assert "timed out during startup" in message


def test_a_head_that_refuses_is_not_retried(fake_ray):
    fake_ray["errors"] = [ConnectionError("unauthenticated")]
    with pytest.raises(
        InvalidInput, match=re.escape("the Ray head at 127.0.0.1:1: unauthenticated")
    ):
        engine.connect("127.0.0.1:1")
    assert fake_ray["inits"] == 1


def test_an_unexpected_error_is_not_hidden(fake_ray):
    fake_ray["errors"] = [KeyError("bug")]
    with pytest.raises(KeyError):
        engine.connect(None)
