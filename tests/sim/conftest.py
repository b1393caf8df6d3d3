"""Shared fixtures of the simulation tests: one robot, one model cache per test session."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path

import pytest

from locoman.robots import Robot
from locoman.sim import MujocoSim, SceneObject, SimParams


@pytest.fixture(scope="session")
def robot() -> Robot:
    return Robot()


@pytest.fixture(scope="session")
def cache_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("mujoco_cache")


@pytest.fixture(scope="session")
def make_sim(robot: Robot, cache_dir: Path) -> Callable[..., MujocoSim]:
    def make(
        objects: Sequence[SceneObject] | None = None, *, params: SimParams | None = None
    ) -> MujocoSim:
        return MujocoSim(robot, objects, params=params, cache_dir=cache_dir)

    return make


@pytest.fixture(scope="module")
def standing_sim(make_sim: Callable[..., MujocoSim]) -> MujocoSim:
    return make_sim()
