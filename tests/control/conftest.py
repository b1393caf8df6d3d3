"""Shared fixtures of the controller tests."""

import numpy as np
import pytest

from locoman.robots import Robot
from tests.control import configurations


@pytest.fixture(scope="session")
def robot() -> Robot:
    return Robot()


@pytest.fixture
def random_q(robot):
    """``random_q(seed)``: half-sitting, joints perturbed inside the limits, the base moved."""

    def make(seed: int) -> np.ndarray:
        return configurations.random_q(robot, seed)

    return make
