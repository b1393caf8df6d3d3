"""The feet keep off the ball's ground disc as the ball moves (a foot on it kicks it away)."""

import numpy as np

from locoman.planning import FootstepPlanner, Replanner
from locoman.robots import Robot
from locoman.scenarios import BallScenario, run_scenario
from locoman.tasks import DiscObstacle


def test_the_ball_covers_its_disc_on_the_ground():
    (disc,) = BallScenario(center=(1.5, -0.2, 0.12), radius=0.12).footprint(
        np.array([1.5, -0.2, 0.12])
    )
    assert (disc.x, disc.y, disc.radius, disc.tall) == (1.5, -0.2, 0.12, False)


def test_a_replanner_target_moves_its_obstacles_with_it():
    planner = FootstepPlanner(Robot())
    plan = planner.plan((2.0, 0.0, 0.2), obstacles=[DiscObstacle(2.0, 0.0, 0.1)])
    assert plan.reached  # the palm target above a low obstacle is reachable
    replanner = Replanner(planner, plan)
    moved = DiscObstacle(2.0, 0.3, 0.1)
    replanner.set_target((2.0, 0.3, 0.2), obstacles=[moved])
    assert replanner.clearance.obstacles == (moved,)
    result = replanner.replan()
    assert result.plan.reached
    sole = planner.sole
    for f in result.plan.footsteps:
        assert (
            moved.clearance(np.array([f.x, f.y, f.yaw]), sole)[0] >= planner.obstacle_margin - 1e-4
        )


def test_no_executed_step_lands_on_a_ball_that_rolled_in_front_of_the_robot():
    # placement 3 rolled 0.3 m sideways: without the ball's disc, the last step's toe
    # landed 4.8 cm into it
    result = run_scenario("ball", sim="kinematic", placement=3, move=(0.0, 0.3), move_at=3.0)
    assert result.success, result.reason
    c = result.grasp_point
    disc = DiscObstacle(float(c[0]), float(c[1]), 0.1)
    sole = Robot().description.sole
    clearances = [
        disc.clearance(np.array([f.x, f.y, f.yaw]), sole)[0] for f in result.footsteps_executed
    ]
    assert min(clearances) >= 0.019  # the planner's 2 cm obstacle margin


def test_a_ball_rolled_into_the_standing_robots_foot_is_grasped_there():
    # a sweep draw (ball seed 31, run 37): the roll ends where the robot's right foot stands.
    # The scripted move pushed the ball into the foot; every replan was then refused ("the
    # current right foot overlaps the ball") and the robot fell stepping away at 17.2 s. The
    # roll now stops against the foot.
    result = run_scenario(
        "ball",
        sim="kinematic",
        seed=514263015,
        target=(-1.9436, 1.7235, 0.1),
        move=(-0.0241, -0.2028),
        move_at=8.4979,
        move_speed=0.293,
        drift=0.0275,
        planner_slowdown=8.058,
        start_yaw=-2.6047,
    )
    assert result.success, result.reason
    c = result.grasp_point
    disc = DiscObstacle(float(c[0]), float(c[1]), 0.1)
    sole = Robot().description.sole
    last = result.footsteps_executed[-2:]
    assert min(disc.clearance(np.array([f.x, f.y, f.yaw]), sole)[0] for f in last) >= 0.0
