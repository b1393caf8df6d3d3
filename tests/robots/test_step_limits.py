"""Step limits shrunk by a safety margin (what the scenario runner plans with)."""

import math

import numpy as np
import pytest

from locoman.errors import InvalidInput
from locoman.robots import Robot
from locoman.robots.description import StepLimits


def test_shrunk_moves_every_bound_inward():
    limits = StepLimits(dx=(-0.2, 0.3), dy=(0.17, 0.32), dyaw=(-0.1, 0.45))
    inner = limits.shrunk(0.005, 0.01)
    assert inner.dx == pytest.approx((-0.195, 0.295))
    assert inner.dy == pytest.approx((0.175, 0.315))
    assert inner.dyaw == pytest.approx((-0.09, 0.44))
    assert limits.shrunk(0.0, 0.0) == limits


@pytest.mark.parametrize(
    ("distance", "angle", "message"),
    [
        (-0.01, 0.0, "step margins must be >= 0"),
        (0.0, float("nan"), "step margins must be >= 0"),
        (0.08, 0.0, "empties the dy range"),
    ],
)
def test_bad_margins_are_refused(distance, angle, message):
    with pytest.raises(InvalidInput, match=message):
        StepLimits().shrunk(distance, angle)


def _relative(prev, step):
    """(dx, dy, dyaw) of ``step`` in the frame of ``prev``, mirrored for a right step."""
    c, s = math.cos(prev.yaw), math.sin(prev.yaw)
    ex, ey = step.x - prev.x, step.y - prev.y
    dx, dy = c * ex + s * ey, -s * ex + c * ey
    dyaw = math.remainder(step.yaw - prev.yaw, 2 * math.pi)
    return (dx, dy, dyaw) if step.side == "left" else (dx, -dy, -dyaw)


def _outside(plan, limits):
    """How many (step, coordinate) pairs of ``plan`` lie outside ``limits`` (1e-6 slack)."""
    pairs = zip(plan.footsteps[1:-1], plan.footsteps[2:], strict=True)
    steps = np.array([_relative(a, b) for a, b in pairs])
    lo = np.array([limits.dx[0], limits.dy[0], limits.dyaw[0]])
    hi = np.array([limits.dx[1], limits.dy[1], limits.dyaw[1]])
    return int(np.sum((steps < lo - 1e-6) | (steps > hi + 1e-6)))


def test_the_planner_plans_inside_the_shrunk_limits():
    from locoman.planning import FootstepPlanner

    robot = Robot()
    margin = (0.02, 0.05)
    inner = robot.description.step_limits.shrunk(*margin)
    target = [-1.0, 0.5, 0.8]  # behind: long turning steps
    plan = FootstepPlanner(robot, step_margin=margin).plan(target)
    assert plan.reached and plan.steps >= 4
    assert _outside(plan, inner) == 0
    # the margin binds: without it some step goes beyond the shrunk limits
    assert _outside(FootstepPlanner(robot).plan(target), inner) > 0
