"""Replanning (Algorithm 2): target moves, landed steps with drift, locks, strategies, failures."""

import numpy as np
import pinocchio as pin
import pytest
from independent_check import check_plan

from locoman.errors import InvalidInput, UnknownChoice
from locoman.planning import DiscObstacle, FootstepChain, Replanner

BALL = np.array([2.0, 0.0, 0.10])


def moved(dx, dy):
    """The ball moved horizontally by (dx, dy) [m]."""
    return BALL + np.array([dx, dy, 0.0])


@pytest.fixture(scope="module")
def plan(planner):
    plan = planner.plan(BALL, hand="right")
    assert plan.reached
    return plan


def poses(plan):
    return np.array([[f.x, f.y, f.yaw] for f in plan.footsteps])


def base_in_anchor(plan, side):
    """The free-flyer pose in the frame of the final footprint of ``side``."""
    f = [f for f in plan.footsteps if f.side == side][-1]
    anchor = pin.SE3(pin.utils.rpyToMatrix(0, 0, f.yaw), np.array([f.x, f.y, 0.0]))
    return anchor.inverse() * pin.XYZQUATToSE3(plan.final_q[:7])


@pytest.mark.parametrize("strategy", ["full", "frozen", "timeout", "stop-and-go"])
def test_target_move_is_reached_and_valid(planner, plan, strategy):
    replanner = Replanner(planner, plan, strategy=strategy)
    target = moved(0.12, -0.07)
    replanner.set_target(target)
    result = replanner.replan()
    assert result.status == "reached", result.reason
    assert result.accepted and not result.late
    assert replanner.plan is result.plan
    assert result.plan.hand_error < 1.5e-3
    assert check_plan(result.plan.to_dict(), target) == []


def test_frozen_keeps_the_posture_relative_to_the_final_stance(planner, plan):
    replanner = Replanner(planner, plan, strategy="frozen")
    replanner.set_target(moved(-0.1, 0.15))
    new = replanner.replan().plan
    assert new.reached
    assert not np.allclose(poses(new)[-2:], poses(plan)[-2:], atol=0.05)  # the stance moved
    np.testing.assert_array_equal(new.final_q[7:], plan.final_q[7:])
    side = plan.footsteps[-1].side
    before, after = base_in_anchor(plan, side), base_in_anchor(new, side)
    np.testing.assert_allclose(after.homogeneous, before.homogeneous, atol=1e-9)
    assert abs(new.com_margin - plan.com_margin) < 1e-12


@pytest.mark.parametrize("strategy", ["full", "frozen"])
def test_landed_step_with_drift_reroots_and_locks(planner, plan, strategy):
    replanner = Replanner(planner, plan, strategy=strategy)
    landed = plan.footsteps[2]
    measured = np.array([landed.x + 0.03, landed.y - 0.02, landed.yaw + 0.04])
    replanner.on_step_landed(landed.side, measured)
    rerooted = replanner.plan
    assert rerooted.steps == plan.steps - 1
    np.testing.assert_allclose(poses(rerooted)[1], measured)
    np.testing.assert_allclose(poses(rerooted)[0], poses(plan)[1])
    locked = poses(rerooted)[2].copy()
    target = moved(0.05, 0.1)
    replanner.set_target(target)
    result = replanner.replan()
    assert result.status == "reached", result.reason
    now = poses(result.plan)
    np.testing.assert_allclose(now[1], measured)
    np.testing.assert_allclose(now[2], locked, atol=1e-9)
    assert check_plan(result.plan.to_dict(), target) == []


def test_landing_validates_its_input(planner, plan):
    replanner = Replanner(planner, plan)
    wrong = "left" if plan.footsteps[2].side == "right" else "right"
    with pytest.raises(InvalidInput):
        replanner.on_step_landed(wrong, (0.0, 0.0, 0.0))
    with pytest.raises(InvalidInput):
        replanner.on_step_landed(plan.footsteps[2].side, (0.0, np.nan, 0.0))
    with pytest.raises(UnknownChoice):
        Replanner(planner, plan, strategy="guess")


@pytest.mark.parametrize(
    ("strategy", "target", "budget_ms"),
    [
        ("full", (2.0, 0.0, 3.0), None),  # above the reach of the palm
        ("frozen", (2.1, 0.0, 0.5), None),  # a frozen posture cannot change the palm height
        ("full", (2.1, 0.1, 0.10), 0.0),
        ("frozen", (2.1, 0.1, 0.10), 0.0),
        ("timeout", (2.1, 0.1, 0.10), 0.0),
    ],
)
def test_failure_leaves_the_previous_plan(planner, plan, strategy, target, budget_ms):
    replanner = Replanner(planner, plan, strategy=strategy)
    replanner.set_target(target)
    result = replanner.replan(budget_ms=budget_ms)
    assert result.status == "failed" and not result.accepted
    assert result.reason
    assert replanner.plan is plan and result.plan is plan
    # the warm state is intact: a feasible replan afterwards still works
    replanner.set_target(moved(0.02, 0.0))
    assert replanner.replan().status == "reached"


def test_timeout_hands_over_only_a_safe_state(planner, plan):
    replanner = Replanner(planner, plan, strategy="timeout")
    target = moved(0.5, 0.3)
    replanner.set_target(target)
    result = replanner.replan(budget_ms=8.0)
    assert result.status in ("reached", "intermediate", "failed")
    if result.status == "intermediate":
        assert result.plan.status == "timeout" and result.iterations > 0
        assert (
            check_plan({**result.plan.to_dict(), "status": "reached"}, target, hand_tol=1.0) == []
        )
    else:
        assert (result.plan is plan) == (result.status == "failed")


@pytest.mark.parametrize(("strategy", "farther"), [("full", 1.5), ("frozen", 0.5)])
def test_step_count_adapts(planner, plan, strategy, farther):
    """Full replanning stretches the strides first (0.5 m more keeps 6 steps), so it is
    pushed 1.5 m; the frozen posture keeps its reach, so 0.5 m adds steps."""
    replanner = Replanner(planner, plan, strategy=strategy)
    replanner.set_target(moved(farther, 0.0))
    result = replanner.replan()
    assert result.status == "reached", result.reason
    assert result.plan.steps > plan.steps
    assert check_plan(result.plan.to_dict(), moved(farther, 0.0)) == []
    replanner.set_target(BALL)
    back = replanner.replan()
    assert back.status == "reached", back.reason
    assert back.plan.steps < result.plan.steps
    assert check_plan(back.plan.to_dict(), BALL) == []


def test_end_jacobian_and_links_match_the_chain():
    """The frozen solver's shortcuts: the last row of the chain Jacobians, links from poses."""
    chain = FootstepChain(
        support=np.array([0.1, -0.1, 0.3]), other=np.array([0.0, 0.1, 0.2]), support_side="right"
    )
    links = np.random.default_rng(0).uniform(-0.3, 0.3, 21)
    footsteps = chain.footsteps(links)
    np.testing.assert_allclose(chain.end_jacobian(footsteps), chain.jacobians(footsteps)[-1])
    np.testing.assert_allclose(chain.links_from_footsteps(footsteps[2:]), links)


@pytest.mark.parametrize("strategy", ["full", "frozen"])
def test_replan_keeps_clear_of_an_obstacle(planner, strategy):
    plan = planner.plan(BALL, obstacles=[DiscObstacle(1.0, 0.0, 0.3)])
    assert plan.reached
    replanner = Replanner(planner, plan, strategy=strategy)
    replanner.set_target(moved(0.1, -0.15))
    result = replanner.replan()
    assert result.status == "reached", result.reason
    fails = check_plan(result.plan.to_dict(), moved(0.1, -0.15), [(1.0, 0.0, 0.3)])
    if strategy == "frozen":  # steps come in pairs along the detour: more than the fewest + 2
        fails = [f for f in fails if "above the fewest" not in f]
    assert fails == []


def test_frozen_moves_the_steps_for_a_target_seen_a_little_higher(planner, plan):
    # a perceived target's height wanders by millimetres: the footsteps still follow it
    # horizontally, and the reach's hand task takes up the height (at most 3 cm)
    replanner = Replanner(planner, plan, strategy="frozen")
    target = moved(0.1, 0.05) + np.array([0.0, 0.0, 0.012])
    replanner.set_target(target)
    result = replanner.replan()
    assert result.status == "reached", result.reason
    new = result.plan
    assert new.footsteps[-1] != plan.footsteps[-1]
    palm = replanner.posture.point(
        replanner.posture.hand, replanner.chain.footsteps(replanner.links)[-1]
    )
    assert np.linalg.norm(palm[:2] - target[:2]) <= planner.hand_tolerance + 1e-9
    assert abs(palm[2] - target[2]) == pytest.approx(0.012, abs=planner.hand_tolerance)
    replanner.set_target(target + np.array([0.0, 0.0, 0.03]))  # 4.2 cm off: refused
    refused = replanner.replan()
    assert refused.status == "failed" and "at most 0.03 m" in refused.reason
