"""Replanning while walking (kinematic simulator): the ball rolls 0.3 m sideways at t = 3 s.

Checks against a plan from scratch to the ball's final place, the step limits and footprint
separation recomputed from the plan JSON's published definitions (`independent_check`), and the
timing rule: a plan reaches the pattern generator only once its compute time has passed.
"""

from __future__ import annotations

import numpy as np
import pytest
from independent_check import polygons_overlap, rectangle, relative_step

from locoman.planning import FootstepPlanner
from locoman.robots import Robot
from locoman.scenarios import RunResult, run_scenario

FINAL_BALL = np.array([2.0, 0.3, 0.10])  # the default ball (2, 0, 0.1) after --move 0 0.3
DT = 0.005  # [s], the control period
MEASURED = 1e-4  # [m, rad], how far a measured sole pose may sit from its footprint


@pytest.fixture(scope="module")
def scratch() -> dict:
    """A plan from scratch to the ball's final grasp point (its top), as JSON."""
    plan = FootstepPlanner(Robot()).plan(FINAL_BALL + np.array([0.0, 0.0, 0.1]))
    assert plan.reached
    return plan.to_dict()


@pytest.fixture(scope="module", params=["full", "frozen"])
def moved_run(request) -> RunResult:
    return run_scenario("ball", sim="kinematic", replan=request.param, move=(0, 0.3), move_at=3)


def step_failures(footsteps: list[dict], plan: dict) -> list[str]:
    """Executed steps outside the step limits or overlapping the previous footprint."""
    lim, sole = plan["step_limits"], plan["sole"]
    fails = []
    for j in range(2, len(footsteps)):
        prev, cur = footsteps[j - 1], footsteps[j]
        for name, v in zip(("dx", "dy", "dyaw"), relative_step(prev, cur), strict=True):
            if not lim[name][0] - MEASURED <= v <= lim[name][1] + MEASURED:
                fails.append(f"step {j}: {name} = {v:.4f} outside {lim[name]}")
        shrunk = (sole["length"] - MEASURED, sole["width"] - MEASURED)
        if polygons_overlap(rectangle(prev, *shrunk), rectangle(cur, *shrunk)):
            fails.append(f"steps {j - 1} and {j} overlap")
    return fails


def test_the_run_reaches_the_moved_ball(moved_run):
    assert moved_run.success, moved_run.reason
    np.testing.assert_allclose(
        moved_run.grasp_point, FINAL_BALL + np.array([0.0, 0.0, 0.1]), atol=1e-9
    )
    assert moved_run.task_error < 0.01


def test_at_most_two_steps_more_than_a_plan_from_scratch(moved_run, scratch):
    scratch_steps = len(scratch["footsteps"]) - 2
    assert len(moved_run.footsteps_executed) - 2 <= scratch_steps + 2


def test_every_executed_step_is_within_its_limits_and_clear_of_the_last(moved_run, scratch):
    footsteps = [f.to_dict() for f in moved_run.footsteps_executed]
    assert step_failures(footsteps, scratch) == []


def test_each_replan_is_listed_and_applied_after_its_compute_time(moved_run):
    replans = moved_run.replans
    assert replans[0].reason == "initial" and replans[0].t == 0.0
    moved = [r for r in replans if "target moved" in r.reason]
    assert moved and all(r.t >= 3.0 for r in moved)  # the ball starts rolling at 3 s
    assert any(r.accepted for r in moved)
    support = moved_run.trace.support
    landings = {  # the samples where a swing ended
        round(float(t), 3)
        for t, before, now in zip(moved_run.trace.t[1:], support, support[1:], strict=False)
        if before != "double" and now == "double"
    }
    # a landing asks for a replan at once; while another plan is in flight (its compute time
    # not yet passed: longer on a loaded machine) it starts when that plan is applied
    applied = {round(r.applied_at, 3) for r in replans if r.applied_at is not None}
    landed = [r for r in replans if "landed step" in r.reason]
    assert landed and {round(r.t, 3) for r in landed} <= landings | applied
    for r in replans[1:]:
        assert r.ms > 0.0
        if r.accepted:
            assert r.steps is not None and r.applied_at is not None
            # due when its compute time has passed, applied at the first tick from then on
            assert r.t + r.ms / 1000 - 1e-9 <= r.applied_at < r.t + r.ms / 1000 + DT + 1e-9
    times = [r.t for r in replans]
    assert times == sorted(times)


def test_the_json_lists_replans_and_perception_updates(moved_run):
    data = moved_run.to_dict()
    for r in data["replans"]:
        assert set(r) == {"t", "ms", "reason", "accepted", "steps", "applied_at", "detail"}
    updates = data["perception_updates"]
    assert data["move"] == {"dx": 0.0, "dy": 0.3, "at": 3.0, "speed": 0.5}
    t = np.array([u["t"] for u in updates])
    np.testing.assert_allclose(np.diff(t), 0.1, atol=DT + 1e-9)  # 10 Hz of simulated time
    assert t[-1] > data["trace"]["t"][-1] - 0.1 - 1e-9
    truth = np.array([u["truth"] for u in updates])
    np.testing.assert_allclose(truth[t < 3.0], [[2.0, 0.0, 0.1]] * int(np.sum(t < 3.0)))
    np.testing.assert_allclose(truth[t > 3.6 + 1e-9], [FINAL_BALL] * int(np.sum(t > 3.6 + 1e-9)))
    for u in updates:  # ideal perception
        assert u["error"] == 0.0 and u["found"] and u["position"] == u["truth"]
    assert data["in_view"] == 1.0


def test_drift_is_corrected_and_the_hand_still_reaches(ball_run):
    result = run_scenario("ball", sim="kinematic", drift=0.01, seed=1)
    assert result.success, result.reason
    assert result.task_error < 0.02
    assert result.to_dict()["drift"] == 0.01
    # the feet landed elsewhere than without drift
    drifted = np.array([[f.x, f.y, f.yaw] for f in result.footsteps_executed])
    straight = np.array([[f.x, f.y, f.yaw] for f in ball_run.footsteps_executed])
    n = min(len(drifted), len(straight))
    assert np.abs(drifted[2:n] - straight[2:n]).max() > 0.002
    np.testing.assert_allclose(drifted[:2], straight[:2], atol=1e-9)  # the start is the same


def test_noisy_perception_reports_each_update_and_still_reaches():
    result = run_scenario(
        "ball", sim="kinematic", perception="noisy", seed=2, move=(0, 0.3), move_at=3
    )
    assert result.success, result.reason
    updates = result.to_dict()["perception_updates"]
    still = []  # errors while the ball is at rest (the filter lags a rolling ball)
    for u in updates:
        assert u["found"] and u["in_view"]
        position, truth = np.array(u["position"]), np.array(u["truth"])
        assert u["error"] == pytest.approx(float(np.linalg.norm(position - truth)))
        if not 3.0 <= u["t"] <= 4.0:
            still.append(u["error"])
    assert 0.0 < max(still) < 0.03  # stereo noise: centimetres at 2 m, filtered
    assert any("target moved" in r.reason and r.t >= 3.0 for r in result.replans)


@pytest.mark.slow
def test_mujoco_reaches_the_moved_ball_with_full_replanning(scratch):
    result = run_scenario("ball", sim="mujoco", replan="full", move=(0, 0.3), move_at=3)
    assert result.success, result.reason
    assert not result.fell
    assert len(result.footsteps_executed) - 2 <= len(scratch["footsteps"]) - 2 + 2
    moved = [r for r in result.replans if "target moved" in r.reason]
    assert moved and any(r.accepted for r in moved)
    np.testing.assert_allclose(result.grasp_point[:2], FINAL_BALL[:2], atol=0.01)
