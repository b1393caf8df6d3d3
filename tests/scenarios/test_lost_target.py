"""A ball that is not where it is estimated is lost (`Sensing.lost`), searched for again."""

from __future__ import annotations

import math

import numpy as np
import pytest

from locoman.robots import Robot
from locoman.scenarios import RunSettings, run_scenario
from locoman.scenarios.ball import BallScenario
from locoman.scenarios.perceive import Perception
from locoman.scenarios.recorder import Recorder
from locoman.scenarios.sensing import Sensing
from locoman.scenarios.start import ready, turned
from locoman.sim.kinematic import KinematicSim
from locoman.sim.object_motion import set_object_state


@pytest.fixture(scope="module")
def robot() -> Robot:
    return Robot()


def _seen(robot: Robot, scenario: BallScenario) -> tuple[KinematicSim, Perception, Sensing]:
    """The robot standing, its camera perception on the ball ahead, which it has seen."""
    sim = KinematicSim(robot, scenario.objects())
    sim.reset(ready(robot, RunSettings().for_robot(robot).control.zc))
    perception = Perception("camera", sim, scenario.target_object, radius=0.1, seed=2)
    sensing = Sensing(scenario, perception, Recorder(robot), occluded=0.3, lost_after=5)
    assert sensing.start() is not None
    return sim, perception, sensing


def test_a_ball_gone_from_where_it_was_seen_is_lost_and_forgotten(robot):
    """The ball leaves its estimated place for one behind the robot: the cameras show that
    place empty, so after ``lost_after`` updates the target is lost and the estimate gone (it
    stayed where the ball had been, and the robot reached into the air there: MuJoCo ball
    sweep seed 81, run 16)."""
    scenario = BallScenario(center=(1.8, 0.1, 0.10))
    sim, perception, sensing = _seen(robot, scenario)
    seen = perception.updates[-1].estimate.position
    assert np.linalg.norm(seen[:2] - (1.8, 0.1)) < 0.05
    set_object_state(sim, "ball", np.array([-1.5, 0.5, 0.1]))
    q = sim.q_measured()
    for k in range(1, 5):
        sensing.update(0.1 * k, q)
        assert not sensing.lost  # a few misses are not a loss
    sensing.update(0.5, q)
    assert sensing.lost
    assert sensing.update(0.6, q) is not None
    assert perception.updates[-1].estimate.position is None  # forgotten, not held there


def test_a_lost_ball_seen_again_is_found_where_it_is(robot):
    scenario = BallScenario(center=(1.8, 0.1, 0.10))
    sim, _, sensing = _seen(robot, scenario)
    set_object_state(sim, "ball", np.array([-1.5, 0.5, 0.1]))
    q = sim.q_measured()
    for k in range(1, 6):
        sensing.update(0.1 * k, q)
    assert sensing.lost
    set_object_state(sim, "ball", np.array([1.6, -0.3, 0.1]))  # back in view, elsewhere
    sighting = sensing.update(0.6, q)
    assert sighting is not None and sighting.new_goal
    assert not sensing.lost
    assert np.linalg.norm(sensing.goal.position[:2] - (1.6, -0.3)) < 0.05


def test_an_estimate_outside_the_images_is_not_counted_as_missed(robot):
    """Not seeing a place the cameras do not look at says nothing: the ball estimated behind
    the robot (its images show the floor ahead) is never lost."""
    scenario = BallScenario(center=(1.8, 0.1, 0.10))
    sim, perception, sensing = _seen(robot, scenario)
    assert perception.shows(np.array([1.8, 0.1, 0.1]))
    assert not perception.shows(np.array([1.8, 3.0, 0.1]))  # beside the view
    set_object_state(sim, "ball", np.array([0.0, -3.0, 0.1]))  # beside, out of any view
    sim.reset(turned(ready(robot, RunSettings().for_robot(robot).control.zc), math.pi))
    q = sim.q_measured()
    for k in range(1, 11):
        sensing.update(0.1 * k, q)
        assert not perception.shows(perception.updates[-1].estimate.position)
    assert not sensing.lost


@pytest.mark.slow  # a 67 s run rendering both cameras at 10 Hz, with a search and a lift
def test_a_ball_that_rolls_out_of_view_is_searched_for_again_and_reached():
    """MuJoCo ball sweep seed 81, run 16, on the kinematic simulator (the same failure before
    the fix: 89.1 cm from the grasp point): the ball, found by the look's search, rolls 0.9 m
    out of the cameras' view during the walk; the robot searches for it from the stance and
    reaches it (it reached where the ball had been)."""
    result = run_scenario(
        "ball",
        sim="kinematic",
        perception="camera",
        seed=732787404,
        drift=0.0311,
        move=(0.394, 0.8086),
        move_at=12.6012,
        move_speed=0.9233,
        planner_slowdown=8.9977,
        start_yaw=0.1707,
        target=(0.2646, -1.8765, 0.1),
        light=(0.8901, -83.337, 20.2305),
    )
    assert result.success, result.reason
    assert any(r.reason == "target searched for again" for r in result.replans)


@pytest.mark.slow  # a 26 s kinematic run
def test_a_ball_that_rolls_from_under_the_palm_is_not_left_as_reached():
    """docs/reliability.md, class 26: the ball rolls away as the hand enters; the hand hides
    it until 0.3 m away, and the reach ended settled on its old place (28.0 cm from it, kinematic
    sweep seed 3, run 1). The estimate moving, the reach is not done: the goal leaves the
    reach, the robot plans again from the stance and reaches the ball."""
    result = run_scenario(
        "ball",
        sim="kinematic",
        perception="noisy",
        seed=543856843,
        drift=0.0204,
        move=(0.4837, -0.2371),
        move_at=12.6916,
        move_speed=0.3957,
        planner_slowdown=5.6938,
        start_yaw=1.557,
        target=(1.9356, 1.1638, 0.1),
    )
    assert result.success, result.reason
    assert any(r.reason == "goal left the reach" for r in result.replans)
