"""The grasp stance (`GraspStance`, docs/reliability.md class 21): the door's plan from any start
yaw of its envelope, and every replan of its walk with the step pruning, ends on a stance that
faces the door and has the handle near the stance's nominal reach point.

Before: from a start yaw of -1.06 rad the initial plan (10 steps) ended 0.04 m from the nominal
point, and the first replan after a landing dropped two pairs of steps and reached with a lean
from a stance 0.46 m off it (0.73 m from the handle): the pull's stand-up straightened the arm
there and the run fell.
"""

import math

import numpy as np
import pinocchio as pin
import pytest

from locoman.errors import InvalidInput
from locoman.geometry import yaw_rotation
from locoman.planning import FootstepPlanner, GraspStance, Replanner
from locoman.robots import Robot
from locoman.scenarios.door import DoorScenario

NOMINAL = np.array([0.30, -0.22])
"""[m] the handle in the frame of a stance facing the door (docs/planning.md's goal stance: 0.30
m ahead, 0.22 m to the right, for a target at table height)."""


@pytest.fixture(scope="module")
def door_planner() -> FootstepPlanner:
    """The planner as `locoman run` makes it (its margins)."""
    return FootstepPlanner(Robot(), com_margin=0.04, step_margin=(0.005, 0.01), joint_margin=0.05)


def turned(robot: Robot, yaw: float) -> np.ndarray:
    """Half-sitting at the origin turned by ``yaw`` [rad]."""
    q = robot.half_sitting()
    q[:7] = pin.SE3ToXYZQUAT(pin.SE3(yaw_rotation(yaw), np.zeros(3)) * pin.XYZQUATToSE3(q[:7]))
    return q


def stance_of(plan) -> tuple[np.ndarray, float]:
    """The midpoint (2,) [m] and mean heading [rad] of a plan's last two footprints."""
    a, b = plan.footsteps[-2], plan.footsteps[-1]
    yaw = a.yaw + 0.5 * math.remainder(b.yaw - a.yaw, 2 * math.pi)
    return np.array([(a.x + b.x) / 2, (a.y + b.y) / 2]), yaw


def check_stance(plan, scenario: DoorScenario) -> None:
    """The plan reaches, its stance faces the door within the heading tolerance and has the
    handle within the radius of the nominal point (the door faces yaw 0: its frame is the
    world's)."""
    stance = scenario.grasp_stance
    assert plan.reached, plan.reason
    middle, yaw = stance_of(plan)
    handle = scenario.door.handle(0.0)[:2]
    assert abs(yaw - scenario.door.yaw) <= stance.heading_tolerance + 1e-4
    assert np.linalg.norm(handle - middle - NOMINAL) <= stance.radius + 1e-4


@pytest.mark.parametrize("start_yaw", [-1.5, -1.06, 0.0, 1.1, 1.5])
def test_the_door_plan_and_its_pruned_replans_end_on_the_grasp_stance(door_planner, start_yaw):
    """Plan from a turned start, then land every planned step and replan (`full`, its step
    pruning included) until the walk has none left: every plan ends on the grasp stance."""
    scenario = DoorScenario.randomized(631794437)  # the fall at 16.90 s (start yaw -1.06)
    plan = door_planner.plan(
        scenario.door.handle(0.0),
        hand="right",
        obstacles=scenario.obstacles(),
        q_start=turned(door_planner.robot, start_yaw),
        grasp_stance=scenario.grasp_stance,
    )
    check_stance(plan, scenario)
    replanner = Replanner(door_planner, plan)
    while replanner.plan.steps > 0:
        step = replanner.plan.footsteps[2]
        replanner.on_step_landed(step.side, step.pose)
        assert replanner.replan().accepted
        check_stance(replanner.plan, scenario)
        assert replanner.plan.grasp_stance == scenario.grasp_stance


def test_a_grasp_stance_needs_one_hand(door_planner):
    scenario = DoorScenario()
    with pytest.raises(InvalidInput, match="one hand"):
        door_planner.plan((1.4, 0.0, 1.0), hand="both", grasp_stance=scenario.grasp_stance)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"radius": 0.04}, "radius > margin"),
        ({"radius": math.nan}, "radius > margin"),
        ({"radius": 0.15, "heading": math.inf}, "heading must be finite"),
        ({"radius": 0.15, "heading_tolerance": 0.01}, "heading_tolerance"),
        ({"radius": 0.15, "heading_tolerance": 4.0}, "heading_tolerance"),
        ({"radius": 0.15, "margin": -0.1}, "radius > margin"),
    ],
)
def test_a_bad_grasp_stance_is_refused_in_one_line(kwargs, message):
    with pytest.raises(InvalidInput, match=message):
        GraspStance(**kwargs)
