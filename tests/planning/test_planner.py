"""The planner on the acceptance cases, checked from the JSON alone; bad input; unreachable."""

import json
from itertools import pairwise

import numpy as np
import pinocchio as pin
import pytest
from independent_check import check_plan, configuration, full_model

from locoman.errors import InvalidInput, UnknownChoice
from locoman.planning import DiscObstacle, FootstepPlanner, PolygonObstacle
from locoman.robots import Robot

CASES = {
    "ball": ((2.0, 0.0, 0.10), ()),
    "table": ((1.5, 0.6, 0.9), ()),
    "within_reach": ((0.3, -0.25, 0.8), ()),
    "behind": ((-1.0, 0.5, 0.8), ()),
    "ball_behind_disc": ((2.0, 0.0, 0.10), ((1.0, 0.0, 0.3),)),
}


@pytest.fixture(scope="module")
def plans(planner):
    out = {}
    for name, (target, discs) in CASES.items():
        plan = planner.plan(target, obstacles=[DiscObstacle(*d) for d in discs])
        out[name] = json.loads(json.dumps(plan.to_dict()))
    return out


@pytest.mark.parametrize("name", list(CASES))
def test_acceptance_case_passes_the_independent_check(plans, name):
    target, discs = CASES[name]
    plan = plans[name]
    assert plan["status"] == "reached", plan["reason"]
    assert check_plan(plan, target, discs) == []
    assert plan["hand_error"] <= 0.001
    assert plan["com_margin"] >= 0.02 - 1e-4


def test_object_within_reach_needs_no_step(plans):
    assert len(plans["within_reach"]["footsteps"]) == 2


def test_far_targets_need_steps(plans):
    for name in ("ball", "table", "behind", "ball_behind_disc"):
        assert len(plans[name]["footsteps"]) > 2


def test_json_has_the_contract_fields(plans):
    plan = plans["ball"]
    for key in (
        "status",
        "target",
        "hand",
        "footsteps",
        "final_q",
        "joint_names",
        "hand_error",
        "com_margin",
        "step_limits",
        "sole",
        "hand_frame",
        "hand_offset",
        "timing_ms",
        "iterations",
        "obstacles",
        "reason",
    ):
        assert key in plan
    assert plan["joint_names"][0] == "root_joint"
    assert len(plan["final_q"]) == 7 + len(plan["joint_names"]) - 1
    assert plan["sole"]["frame"] == {"left": "L_ANKLE_P_S", "right": "R_ANKLE_P_S"}
    assert plan["hand_frame"] == "R_WRIST_Y_S"
    assert [f["side"] for f in plan["footsteps"][:2]] == ["right", "left"]  # other foot, support
    assert plan["step_limits"] == {"dx": [-0.2, 0.3], "dy": [0.17, 0.32], "dyaw": [-0.1, 0.45]}
    assert plans["ball_behind_disc"]["obstacles"] == [
        {"type": "disc", "x": 1.0, "y": 0.0, "radius": 0.3}
    ]


def test_palm_down_points_the_hand_at_the_ground(planner):
    plan = planner.plan((2.0, 0.0, 0.10), orientation="palm_down").to_dict()
    assert plan["status"] == "reached", plan["reason"]
    assert check_plan(plan, (2.0, 0.0, 0.10)) == []
    model = full_model()
    data = model.createData()
    pin.framesForwardKinematics(
        model, data, configuration(model, plan["joint_names"], np.array(plan["final_q"]))
    )
    M = data.oMf[model.getFrameId(plan["hand_frame"])]
    axis = M.rotation @ np.array(plan["hand_offset"])
    assert axis[2] / np.linalg.norm(axis) < -np.cos(0.011)


def test_left_hand_and_polygon_obstacle(planner):
    square = PolygonObstacle(np.array([[0.8, -0.3], [1.2, -0.3], [1.2, 0.3], [0.8, 0.3]]))
    plan = planner.plan((2.0, 0.3, 0.7), hand="left", obstacles=[square])
    d = plan.to_dict()
    assert d["status"] == "reached", d["reason"]
    assert check_plan(d, (2.0, 0.3, 0.7)) == []
    assert d["hand_frame"] == "L_WRIST_Y_S"
    for f in plan.footsteps:
        assert square.clearance(np.array([f.x, f.y, f.yaw]), planner.sole)[0] > 0


@pytest.mark.parametrize(
    ("kwargs", "error", "message"),
    [
        (
            {"target": (1.0, float("nan"), 0.5)},
            InvalidInput,
            r"target must be 3 finite numbers \[m\], got \[1.0, nan, 0.5\]",
        ),
        (
            {"target": (1.0, 0.5)},
            InvalidInput,
            r"target must be 3 finite numbers \[m\], got shape \(2,\)",
        ),
        ({"target": (1.0, np.inf, 0.5)}, InvalidInput, "target must be 3 finite numbers"),
        ({"target": "abc"}, InvalidInput, "target must be 3 finite numbers"),
        (
            {"target": (1, 0, 1), "hand": "middle"},
            UnknownChoice,
            "unknown hand 'middle'; valid: left, right, both",
        ),
        (
            {"target": (1, 0, 1), "support": "both"},
            UnknownChoice,
            "unknown support 'both'; valid: left, right",
        ),
        ({"target": (1, 0, 1), "orientation": "up"}, InvalidInput, "unknown hand orientation 'up'"),
        (
            {"target": (1, 0, 1), "obstacles": [(1, 0, 0.3)]},
            InvalidInput,
            "obstacles must be DiscObstacle or PolygonObstacle",
        ),
        (
            {"target": (1, 0, 1), "q_start": np.zeros(5)},
            InvalidInput,
            "q_start must be 39 finite numbers",
        ),
    ],
)
def test_bad_input_raises_one_line(planner, kwargs, error, message):
    target = kwargs.pop("target")
    with pytest.raises(error, match=message) as info:
        planner.plan(target, **kwargs)
    assert "\n" not in str(info.value)


def test_negative_obstacle_radius_is_invalid():
    with pytest.raises(InvalidInput, match=r"disc obstacle radius must be >= 0 m, got -0\.3"):
        DiscObstacle(1.0, 0.0, -0.3)


def test_q_start_off_the_ground_is_invalid(planner):
    q = planner.robot.half_sitting()
    q[2] += 0.1
    with pytest.raises(InvalidInput, match="q_start must stand with both soles flat on the ground"):
        planner.plan((1.0, 0.0, 0.8), q_start=q)


@pytest.mark.parametrize(
    ("target", "discs", "reason"),
    [
        ((1.0, 0.0, 3.0), (), "target height 3.00 m is above the reach of the right palm"),
        ((50.0, 0.0, 0.8), (), "target is 50.0 m away, beyond the maximum walking distance 10.0 m"),
        ((1.0, 0.0, 0.5), ((1.1, 0.0, 0.3, True),), "target (1.00, 0.00) lies inside obstacle 0"),
        ((1.0, 0.0, -0.2), (), "target is below the ground"),
        ((1.0, 0.0, 0.5), ((0.0, 0.2, 0.1),), "the current left foot overlaps obstacle 0"),
    ],
)
def test_out_of_range_goals_are_unreachable_at_once(planner, target, discs, reason):
    plan = planner.plan(target, obstacles=[DiscObstacle(*d) for d in discs])
    assert plan.status == "unreachable"
    assert plan.reason.startswith(reason)
    assert "\n" not in plan.reason
    assert plan.iterations == 0
    assert plan.steps == 0  # never a plan that violates a constraint: the robot stays put
    np.testing.assert_allclose(plan.final_q, planner.robot.half_sitting())


def test_goal_out_of_reach_is_found_unreachable_by_the_iterations(planner):
    plan = planner.plan((0.5, 0.0, 2.18))  # under the kinematic bound (2.20 m), out of reach
    assert plan.status == "unreachable"
    assert plan.reason
    assert plan.steps == 0


def test_plan_from_another_start(planner):
    first = planner.plan((1.0, -0.5, 0.7))
    assert first.reached
    follow = planner.plan((1.6, -0.2, 0.7), q_start=first.final_q)
    d = follow.to_dict()
    assert d["status"] == "reached", d["reason"]
    assert check_plan(d, (1.6, -0.2, 0.7)) == []
    start = {f["side"]: [f["x"], f["y"], f["yaw"]] for f in d["footsteps"][:2]}
    end = {f.side: [f.x, f.y, f.yaw] for f in first.footsteps[-2:]}
    for side in ("left", "right"):
        np.testing.assert_allclose(start[side], end[side], atol=1e-3)


@pytest.mark.parametrize("guess", ["none", "walk"])
def test_algorithm_1_from_zero_links_and_the_walking_guess(guess):
    planner = FootstepPlanner(Robot(), initial_guess=guess)
    target = (1.6, -0.3, 0.5)
    plan = planner.plan(target)
    d = plan.to_dict()
    assert d["status"] == "reached", d["reason"]
    assert check_plan(d, target) == []
    links = [len(h) - 2 for h in plan.history]
    if guess == "none":  # Algorithm 1: the chain grows from zero links, one step in place at a time
        assert links[0] == 0
        assert all(b - a in (0, 1) for a, b in pairwise(links) if b >= a)
        assert max(links) >= plan.steps > 0
    else:
        assert links[0] > 0


def test_repr_and_history(planner):
    plan = planner.plan((1.2, 0.0, 0.8))
    assert repr(plan).startswith("Plan(reached, right hand -> [1.2, 0.0, 0.8], ")
    assert len(plan.history) == plan.iterations
    assert "FootstepPlanner(" in repr(planner)
