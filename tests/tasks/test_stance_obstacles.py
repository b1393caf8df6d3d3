"""`clear_of_stance`: the obstacles of a plan from a stance whose sole stands on one of them."""

import numpy as np
import pytest

from locoman.planning import FootstepPlanner
from locoman.planning.entry import sole_poses
from locoman.robots import Robot
from locoman.tasks import DiscObstacle, PolygonObstacle
from locoman.tasks.stance_obstacles import clear_of_stance

ROBOT = Robot()
SOLE = ROBOT.description.sole
FEET = sole_poses(ROBOT, ROBOT.half_sitting())
MARGIN = 0.02


def gap(obstacle):
    """The obstacle's clearance from the nearer half-sitting sole [m], negative on it."""
    return min(obstacle.clearance(f, SOLE)[0] for f in FEET.values())


def test_a_disc_under_a_sole_shrinks_until_the_sole_is_the_margin_clear_of_it():
    disc = DiscObstacle(0.2, -0.12, 0.1, label="ball")
    assert gap(disc) < -0.02
    (shrunk,) = clear_of_stance([disc], FEET.values(), SOLE, MARGIN)
    assert (shrunk.x, shrunk.y, shrunk.label) == (disc.x, disc.y, disc.label)
    assert shrunk.radius < disc.radius
    assert gap(shrunk) == pytest.approx(MARGIN, abs=1e-9)


def test_obstacles_clear_of_the_soles_stay_and_those_that_cannot_shrink_are_left_out():
    clear = DiscObstacle(1.0, 0.0, 0.1)
    near = DiscObstacle(0.24, -0.05, 0.1)  # 1.4 cm off a toe: within the margin, not on it
    covered = DiscObstacle(0.0, -0.096, 0.05)  # under the right sole's centre
    box = PolygonObstacle(np.array([[0.05, -0.3], [0.4, -0.3], [0.4, -0.05], [0.05, -0.05]]))
    assert 0 < gap(near) < MARGIN and gap(covered) < 0 and gap(box) < 0
    kept = clear_of_stance([clear, near, covered, box], FEET.values(), SOLE, MARGIN)
    assert kept == [clear, near]


@pytest.mark.parametrize("ball", [(0.2, 0.0), (0.22, -0.1)])
def test_a_plan_from_a_stance_on_the_balls_disc_steps_no_deeper_into_it(ball):
    """The MuJoCo wall sweep seed 82, run 38 (class 35): the ball's disc was left out of the
    plan from a stance whose toe overlapped it, and the plan stepped 7 cm from the ball's
    centre, kicking it away. Here the plan from half-sitting with a toe on the disc of a ball
    in front (left out, the plans step 4.2 and 2.6 cm into the disc, the toe 1.3 and 0.6 cm)
    goes no deeper into it than the stance is."""
    disc = DiscObstacle(*ball, 0.1, label="ball")
    stance = gap(disc)
    assert stance < 0
    planner = FootstepPlanner(ROBOT, step_margin=(0.005, 0.01))
    obstacles = clear_of_stance([disc], FEET.values(), SOLE, planner.obstacle_margin)
    plan = planner.plan(np.array([*ball, 0.2]), hand="right", obstacles=obstacles)
    assert plan.reached and plan.steps > 0
    deepest = min(disc.clearance(f.pose, SOLE)[0] for f in plan.footsteps[2:])
    assert deepest >= stance - 1e-6, (deepest, stance)
