"""The chain's initial guess: a walk within the step limits onto the goal stance, a grid path."""

from itertools import pairwise

import numpy as np
import pytest

from locoman.geometry import relative, stance_midpoint, wrap_angle
from locoman.planning.chain import FootstepChain
from locoman.planning.grid_path import grid_path
from locoman.planning.initial_guess import WalkGuess, foot_of, goal_stance, lookahead
from locoman.robots import load_description
from locoman.tasks import DiscObstacle, side_step_limits

LIMITS = load_description("jvrc1").step_limits
WIDTH = 0.192


def _chain(support="left"):
    feet = {"left": np.array([0.0, WIDTH / 2, 0.0]), "right": np.array([0.0, -WIDTH / 2, 0.0])}
    other = "right" if support == "left" else "left"
    return FootstepChain(support=feet[support], other=feet[other], support_side=support)


@pytest.mark.parametrize(
    "goal", [(1.7, 0.2, 0.1), (-0.8, 0.2, 2.9), (0.2, -1.7, -1.5), (3.7, 0.2, 0.0)]
)
@pytest.mark.parametrize("support", ["left", "right"])
def test_walk_stays_within_the_limits_and_ends_on_the_goal(goal, support):
    goal = np.array(goal)
    chain = _chain(support)
    poses = WalkGuess(LIMITS, width=WIDTH).footsteps(chain, goal)
    sides = chain.sides(len(poses))[2:]
    previous = chain.support
    for pose, side in zip(poses, sides, strict=True):
        box = side_step_limits(LIMITS, side)
        step = relative(previous, pose)
        assert np.all(step >= box[:, 0] - 1e-12) and np.all(step <= box[:, 1] + 1e-12)
        previous = pose
    final = stance_midpoint(poses[-1], poses[-2])
    assert np.linalg.norm(final[:2] - goal[:2]) < 0.05  # close: the optimizer refines it
    assert abs(wrap_angle(final[2] - goal[2])) < 0.1


def test_goal_stance_puts_the_reach_point_on_the_target():
    target = np.array([2.0, 0.5])
    reach = np.array([0.3, -0.22])
    goal = goal_stance(np.zeros(2), target, reach)
    c, s = np.cos(goal[2]), np.sin(goal[2])
    np.testing.assert_allclose(goal[:2] + np.array([[c, -s], [s, c]]) @ reach, target, atol=1e-9)
    np.testing.assert_allclose(goal[2], np.arctan2(goal[1], goal[0]), atol=1e-3)
    np.testing.assert_allclose(
        foot_of(goal, "left", WIDTH)[:2] - goal[:2], [-s * WIDTH / 2, c * WIDTH / 2]
    )


@pytest.mark.parametrize("ahead", [0.0, 0.1, 0.25])
def test_a_target_nearer_than_the_reach_is_faced_from_a_step_back(ahead):
    # docs/reliability.md class 37: facing along the walk from the start, a target nearer than
    # the reach turned the goal stance around to its far side (heading pi, 0.55 m away for a
    # target 0.25 m ahead), and the walking guess turned the robot round in 12 steps.
    reach = np.array([0.3, 0.0])
    target = np.array([ahead, 0.0])
    goal = goal_stance(np.zeros(2), target, reach)
    np.testing.assert_allclose(goal, [ahead - 0.3, 0.0, 0.0], atol=1e-9)


def test_grid_path_goes_around_a_disc():
    disc = DiscObstacle(1.0, 0.0, 0.3)
    path = grid_path(np.zeros(2), np.array([1.7, 0.2]), [disc], clearance=0.25)
    assert path is not None
    np.testing.assert_allclose(path[0], [0, 0])
    np.testing.assert_allclose(path[-1], [1.7, 0.2])
    t = np.linspace(0, 1, 50)[:, None]
    samples = np.vstack([a + t * (b - a) for a, b in pairwise(path)])
    assert disc.signed_distance(samples).min() > 0.25 - 0.05  # within a grid cell of the clearance
    assert (
        grid_path(np.zeros(2), np.array([1.0, 0.1]), [disc], clearance=0.25) is None
    )  # goal blocked


def test_lookahead_runs_along_the_path():
    path = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]])
    np.testing.assert_allclose(lookahead(path, np.array([0.2, 0.1]), 0.5), [0.7, 0.0])
    np.testing.assert_allclose(lookahead(path, np.array([0.9, 0.0]), 0.5), [1.0, 0.4])
    np.testing.assert_allclose(lookahead(path, np.array([1.0, 0.9]), 0.5), [1.0, 1.0])
