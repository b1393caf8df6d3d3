"""Shared fixtures of the planning tests."""

import pytest

from locoman.planning import FootstepPlanner
from locoman.robots import Robot


@pytest.fixture(scope="module")
def planner() -> FootstepPlanner:
    """The default planner on JVRC-1, one per test module."""
    return FootstepPlanner(Robot())
