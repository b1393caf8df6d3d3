"""A replan that fails or comes too late leaves the previous plan executing (forced here by
replacing `Replanner.replan`), in the kinematic simulator."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from locoman.planning import FootstepPlanner, Replanner
from locoman.planning.replanner import ReplanResult
from locoman.robots import Robot
from locoman.scenarios import RunSettings, run_scenario

BALL_TOP = np.array([2.0, 0.0, 0.2])  # the default ball's grasp point [m]
MEASURED = 1e-4  # [m, rad], how far a measured sole pose may sit from its footprint


@pytest.fixture(scope="module")
def initial_plan() -> np.ndarray:
    """(n, 3) footprints of the run's initial plan (the planner is deterministic)."""
    settings = RunSettings()
    planner = FootstepPlanner(
        Robot(),
        com_margin=settings.planner.com_margin,
        step_margin=settings.planner.step_margin,
        joint_margin=settings.control.limit_margin,
    )
    plan = planner.plan(BALL_TOP)
    return np.array([[f.x, f.y, f.yaw] for f in plan.footsteps])


def executed(result) -> np.ndarray:
    return np.array([[f.x, f.y, f.yaw] for f in result.footsteps_executed])


def walked(result, initial_plan: np.ndarray) -> np.ndarray:
    """The executed footprints of the first walk (those of the initial plan's length)."""
    return executed(result)[: len(initial_plan)]


def from_the_walk(result) -> list:
    """The replans of the walk (not those from the stance once the goal left the reach)."""
    return [r for r in result.replans[1:] if r.reason != "goal left the reach"]


def test_failed_replans_leave_the_initial_plan_walking(monkeypatch, initial_plan):
    def failing(self, *, budget_ms=None):
        return ReplanResult("failed", self.plan, "forced failure", False, 5.0, 0, self.strategy)

    monkeypatch.setattr(Replanner, "replan", failing)
    result = run_scenario("ball", sim="kinematic", move=(0.0, 0.3), move_at=3.0)
    later = from_the_walk(result)
    assert {r.reason for r in later} >= {"landed step", "target moved"}
    for r in later:
        assert not r.accepted and r.detail == "forced failure"
        assert r.applied_at is None and r.steps is None
    np.testing.assert_allclose(walked(result, initial_plan), initial_plan, atol=MEASURED)
    # the ball's new place is out of the initial plan's reach: a plan from the stance
    np.testing.assert_allclose(result.grasp_point, [2.0, 0.3, 0.2], atol=1e-9)
    assert any(r.reason == "goal left the reach" and r.accepted for r in result.replans)


def test_late_replans_are_dropped_and_the_initial_plan_goes_on(monkeypatch, initial_plan):
    """Every replan takes 2 s: a stepping period later, the step after the locked one has
    lifted off with the previous plan's footprint, so the new plan is dropped."""
    real = Replanner.replan

    def slow(self, *, budget_ms=None):
        return dataclasses.replace(real(self, budget_ms=budget_ms), ms=2000.0)

    monkeypatch.setattr(Replanner, "replan", slow)
    result = run_scenario("ball", sim="kinematic", move=(0.0, 0.3), move_at=3.0)
    later = from_the_walk(result)
    late = [r for r in later if r.detail.startswith("late")]
    assert late and any("target moved" in r.reason for r in late)
    assert any("retry" in r.reason for r in later)  # a dropped plan is asked for again
    for r in later:
        assert not r.accepted and r.applied_at is None
    np.testing.assert_allclose(walked(result, initial_plan), initial_plan, atol=MEASURED)


def test_stop_and_go_steps_in_place_while_a_replan_is_late(monkeypatch):
    """Every replan takes 1.5 s: the feet step in place (pairs) until it is due, then walk it."""
    real = Replanner.replan

    def slow(self, *, budget_ms=None):
        return dataclasses.replace(real(self, budget_ms=budget_ms), ms=1500.0)

    monkeypatch.setattr(Replanner, "replan", slow)
    result = run_scenario(
        "ball", sim="kinematic", replan="stop-and-go", move=(0.0, 0.3), move_at=3.0
    )
    assert result.success, result.reason
    later = result.replans[1:]
    assert later and all(r.accepted for r in later)  # none dropped: the walk waited
    for r in later:
        assert r.applied_at >= r.t + 1.5 - 1e-9
    waited = [r for r in later if "steps in place" in r.detail]
    assert waited
    feet = executed(result)
    in_place = [j for j in range(4, len(feet)) if np.allclose(feet[j], feet[j - 2], atol=MEASURED)]
    assert len(in_place) >= 2 * len(waited)  # each wait is at least a pair
