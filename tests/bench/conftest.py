"""Shared fixtures of the benchmark tests: JVRC-1, and the MuJoCo perception stage (skipped
without a headless OpenGL backend)."""

from __future__ import annotations

import pytest

from locoman.bench.stage import BallStage
from locoman.errors import RendererUnavailable
from locoman.robots import Robot


@pytest.fixture(scope="session")
def robot() -> Robot:
    return Robot()


@pytest.fixture(scope="module")
def stage(tmp_path_factory):
    """JVRC-1 and a ball in MuJoCo, rendered by the head cameras (one per test module)."""
    try:
        stage = BallStage(cache_dir=tmp_path_factory.mktemp("mujoco_cache"))
    except RendererUnavailable as e:
        pytest.skip(f"no headless OpenGL backend can start here: {e}")
    yield stage
    stage.close()
