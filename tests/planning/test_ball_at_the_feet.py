"""Class 90 (docs/reliability.md): a plan from the stance for a ball that rolled to the feet.

The walking guess's straight walk and grid path kept every stance centre `Approach.clearance`
(0.24 m) from the ball, the start included: a ball 0.15 m ahead of the stance blocked every walk
away from it, no guess was made, and Algorithm 1 from zero links stalled bent over it ("adding
steps stopped helping: the right palm stays 0.038 m from the target with 2 steps", the
kinematic ball sweep seed 142, run 128). An obstacle the start already stands nearer now blocks
only what comes nearer still."""

from __future__ import annotations

import math

import numpy as np
import pytest

from locoman.geometry import stance_midpoint
from locoman.planning import FootstepPlanner
from locoman.planning.entry import sole_poses
from locoman.planning.grid_path import Grid
from locoman.robots import Robot
from locoman.robots.knees import bent_knee_limits
from locoman.scenarios.settings import RunSettings
from locoman.tasks.obstacles import DiscObstacle
from locoman.tasks.stance_obstacles import clear_of_stance

BALL = 0.1  # [m] the ball's radius (its grasp point on top)
RUN_128 = np.array(  # the controller's configuration of run 128's stand-up, staggered feet
    [
        -1.10378, -0.55607, 0.75163, 0.0, -0.0, 0.98267, -0.18536, -0.73732, 0.05611,
        -0.07903, 1.13491, -0.10269, -0.3989, -0.52217, -0.05366, 0.10359, 1.21759, 0.12794,
        -0.69726, 0.00805, 0.54286, 0.0479, -0.07521, 0.17054, 0.00021, -0.52987, 0.0001,
        6e-05, 0.0001, -0.02759, -0.00678, 0.59588, -0.07492, -0.17311, -0.0006, -0.52976,
        -6e-05, -0.00019, -0.0001,
    ]
)  # fmt: skip


@pytest.fixture(scope="module")
def run_planner() -> FootstepPlanner:
    """The planner as a run makes it (`run_scenario`: its margins, the knees kept bent)."""
    robot, settings = Robot(), RunSettings()
    planner = FootstepPlanner(
        robot,
        com_margin=settings.planner.com_margin,
        step_margin=settings.planner.step_margin,
        joint_margin=settings.control.limit_margin,
    )
    limits = planner.joint_limits
    bend = settings.planner.knee_bend
    limits.set_target(
        bent_knee_limits(robot, limits.lower, limits.upper, bend, robot.half_sitting())
    )
    return planner


def _draws(n: int, seed: int) -> list[tuple[float, float, float, float]]:
    """``n`` (ahead, side, distance, heading) [m, m, m, rad]: a ball ``ahead`` of a stance
    centre and to its ``side`` (nearer than the walk clearance), a goal ``distance`` behind
    the stance, facing ``heading``."""
    rng = np.random.default_rng(seed)
    return [
        (rng.uniform(0.12, 0.22), rng.uniform(-0.1, 0.1), rng.uniform(0.3, 0.8), rng.uniform(-3, 3))
        for _ in range(n)
    ]


@pytest.mark.parametrize(("ahead", "side", "distance", "heading"), _draws(8, seed=90))
def test_a_walk_away_from_a_ball_at_the_stance_is_not_blocked(
    run_planner, ahead, side, distance, heading
):
    approach = run_planner.starts.approach
    c, s = math.cos(heading), math.sin(heading)
    start = np.array([0.3, -0.2, heading])
    ball = start[:2] + np.array([c * ahead - s * side, s * ahead + c * side])
    disc = DiscObstacle(float(ball[0]), float(ball[1]), BALL)
    assert disc.signed_distance(start[None, :2])[0] < approach.clearance  # the case
    goal = start[:2] - distance * np.array([c, s])
    assert not approach.blocked(start, np.array([*goal, heading]), [disc])
    grid = Grid(start[:2], goal[None], [disc], clearance=approach.clearance, resolution=0.1)
    assert grid.path(goal) is not None
    toward = start[:2] + 2 * ahead * np.array([c, s])  # over the ball: still blocked
    assert approach.blocked(start, np.array([*toward, heading]), [disc])


def _balls(n: int, seed: int) -> list[tuple[float, float]]:
    """``n`` balls (ahead, side) [m] of a stance centre, nearer than the walk clearance."""
    rng = np.random.default_rng(seed)
    return [(rng.uniform(0.12, 0.22), rng.uniform(-0.1, 0.1)) for _ in range(n)]


@pytest.mark.parametrize(("ahead", "side"), _balls(10, seed=1))
def test_a_ball_that_rolled_to_the_feet_is_planned_for_from_the_stance(run_planner, ahead, side):
    """From run 128's staggered stance, a ball 0.12 to 0.22 m ahead of its centre."""
    robot = run_planner.robot
    feet = sole_poses(robot, RUN_128)
    x0, y0, yaw = stance_midpoint(feet["left"], feet["right"])
    c, s = math.cos(yaw), math.sin(yaw)
    x, y = x0 + c * ahead - s * side, y0 + s * ahead + c * side
    discs = [DiscObstacle(x, y, BALL)]
    obstacles = clear_of_stance(discs, feet.values(), run_planner.sole, run_planner.obstacle_margin)
    plan = run_planner.plan((x, y, 2 * BALL), hand="right", obstacles=obstacles, q_start=RUN_128)
    assert plan.reached, plan.reason
