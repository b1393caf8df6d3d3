"""Shared fixtures: the robot, and random linearization points of the augmented robot."""

import numpy as np
import pytest

from locoman.planning.augmented import AugmentedRobot
from locoman.planning.chain import FootstepChain
from locoman.robots import Robot
from locoman.tasks import side_step_limits


@pytest.fixture(scope="session")
def robot() -> Robot:
    return Robot()


def _random_point(robot: Robot, rng: np.random.Generator, n_links: int):
    """An augmented robot with ``n_links`` random links inside the step limits, and a random q."""
    chain = FootstepChain(
        support=np.array([0.1, -0.1, 0.2]), other=np.array([0.05, 0.1, 0.15]), support_side="right"
    )
    sides = chain.sides(n_links)[2:]
    links = (
        np.concatenate(
            [rng.uniform(*side_step_limits(robot.description.step_limits, s).T) for s in sides]
        )
        if n_links
        else np.zeros(0)
    )
    q = robot.half_sitting()
    span = robot.upper_limits - robot.lower_limits
    q[7:] = np.clip(
        q[7:] + rng.uniform(-0.15, 0.15, q[7:].size) * np.minimum(span, 1.0),
        robot.lower_limits,
        robot.upper_limits,
    )
    v = np.zeros(robot.nv)
    v[:6] = rng.normal(0.0, 0.2, 6)
    q = robot.integrate(q, v)
    return AugmentedRobot(robot, chain), q, links


def _numeric_jacobian(task, aug: AugmentedRobot, q, links, eps=1e-6):
    """Central finite differences of ``task.error`` w.r.t. the augmented step."""
    n = aug.robot.nv + links.size
    columns = []
    for i in range(n):
        dx = np.zeros(n)
        dx[i] = eps
        fp = task.error(aug.state(*aug.integrate(q, links, dx)))
        fm = task.error(aug.state(*aug.integrate(q, links, -dx)))
        columns.append((fp - fm) / (2 * eps))
    return np.column_stack(columns)


@pytest.fixture(scope="session")
def random_point():
    """``random_point(robot, rng, n_links) -> (augmented robot, q, links)``."""
    return _random_point


@pytest.fixture(scope="session")
def numeric_jacobian():
    """``numeric_jacobian(task, aug, q, links) -> (m, n)`` central differences."""
    return _numeric_jacobian
