"""Shared fixtures of the controller tests."""

import numpy as np
import pytest

from locoman.robots import Robot


@pytest.fixture(scope="session")
def robot() -> Robot:
    return Robot()


@pytest.fixture
def random_q(robot):
    """``random_q(seed)``: half-sitting, joints perturbed inside the limits, the base moved."""

    def make(seed: int) -> np.ndarray:
        rng = np.random.default_rng(seed)
        q = robot.half_sitting()
        q[7:] = np.clip(
            q[7:] + rng.uniform(-0.2, 0.2, q[7:].size), robot.lower_limits, robot.upper_limits
        )
        v = np.zeros(robot.nv)
        v[:6] = rng.normal(0.0, 0.2, 6)
        return robot.integrate(q, v)

    return make
