"""A replan that fails or comes too late leaves the previous plan executing (forced here by
replacing `Replanner.replan`), in the kinematic simulator."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from locoman.geometry import relative
from locoman.planning import FootstepPlanner, Replanner
from locoman.planning.replanner import ReplanResult
from locoman.robots import Robot
from locoman.scenarios import RunSettings, run_scenario
from locoman.scenarios.phases.approach import MOVED_OFF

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


FROM_STANCE = ("goal left the reach", MOVED_OFF)  # the reasons of plans from the stance


def from_the_walk(result) -> list:
    """The replans of the walk (not those from the stance once the goal left the reach or the
    walk ended off it)."""
    return [r for r in result.replans[1:] if r.reason not in FROM_STANCE]


def links(poses: np.ndarray) -> np.ndarray:
    """(n - 2, 3) each footprint in the frame of the one before (from footprint 2 on)."""
    return np.array([relative(poses[j - 1], poses[j]) for j in range(2, len(poses))])


def test_failed_replans_leave_the_initial_plan_walking(monkeypatch, initial_plan):
    def failing(self, **kwargs):
        return ReplanResult("failed", self.plan, "forced failure", False, 5.0, 0, self.strategy)

    monkeypatch.setattr(Replanner, "replan", failing)
    result = run_scenario("ball", sim="kinematic", move=(0.0, 0.3), move_at=3.0)
    later = from_the_walk(result)
    assert {r.reason for r in later} >= {"landed step", "target moved"}
    for r in later:
        assert not r.accepted and r.detail == "forced failure"
        assert r.applied_at is None and r.steps is None
    # each step commanded from where the stance foot landed: the initial plan's steps
    feet = walked(result, initial_plan)
    np.testing.assert_allclose(feet[:2], initial_plan[:2], atol=MEASURED)
    np.testing.assert_allclose(links(feet), links(initial_plan), atol=MEASURED)
    # the ball's new place is out of the initial plan's reach: a plan from the stance at the
    # walk's end (class 89)
    np.testing.assert_allclose(result.grasp_point, [2.0, 0.3, 0.2], atol=1e-9)
    assert any(r.reason == MOVED_OFF and r.accepted for r in result.replans)


def test_a_late_replan_is_dropped_and_the_next_ones_plan_from_where_the_walk_will_be(
    monkeypatch,
):
    """Every replan takes 2 s, more than two stepping periods. The first (no delay measured
    yet) locks the next footprint alone: the step after it lifts off with the previous plan's
    footprint, so the new plan is dropped. The next ones lock the footprints whose steps lift
    off within 1.5 times that delay (`AHEAD`): they are applied, and the palm reaches the ball
    where it rolled."""
    real = Replanner.replan

    def slow(self, **kwargs):
        return dataclasses.replace(real(self, **kwargs), ms=2000.0)

    monkeypatch.setattr(Replanner, "replan", slow)
    result = run_scenario("ball", sim="kinematic", move=(0.0, 0.3), move_at=3.0)
    assert result.success, result.reason
    first, *rest = from_the_walk(result)
    assert not first.accepted and first.detail.startswith("late") and first.applied_at is None
    assert any("retry" in r.reason for r in rest)  # a dropped plan is asked for again
    applied = [r for r in rest if r.applied_at is not None]
    assert applied
    for r in applied:
        assert r.applied_at >= r.t + 2.0 - 1e-9


def test_stop_and_go_steps_in_place_while_a_replan_is_late(monkeypatch):
    """Every replan takes 1.5 s: the feet step in place (pairs) until it is due, then walk it."""
    real = Replanner.replan

    def slow(self, **kwargs):
        return dataclasses.replace(real(self, **kwargs), ms=1500.0)

    monkeypatch.setattr(Replanner, "replan", slow)
    result = run_scenario(
        "ball", sim="kinematic", replan="stop-and-go", move=(0.0, 0.3), move_at=3.0
    )
    assert result.success, result.reason
    # (a replan asked for at the last landing is due after the walk: recorded as dropped)
    later = [r for r in result.replans[1:] if r.detail != "late: the walk had ended"]
    assert later and all(r.accepted for r in later)  # none dropped: the walk waited
    for r in later:
        assert r.applied_at >= r.t + 1.5 - 1e-9
    waited = [r for r in later if "steps in place" in r.detail]
    assert waited
    feet = executed(result)
    in_place = [j for j in range(4, len(feet)) if np.allclose(feet[j], feet[j - 2], atol=MEASURED)]
    assert len(in_place) >= 2 * len(waited)  # each wait is at least a pair
