"""Steps under landing drift: each step is commanded within the step limits from where the
stance foot landed as the controller holds it (`OnlinePlan`), the drift added on top
(docs/reliability.md, classes 8 and 85).

The walk runs on the pattern generator alone (no controller, no simulator): each step lands
where the generator puts it, its commanded target plus its landing error, as in the kinematic
simulator."""

import dataclasses

import numpy as np
import pytest

from locoman.geometry import Footstep, relative
from locoman.planning import FootstepPlanner, Replanner
from locoman.robots import Robot
from locoman.scenarios import StepDrift
from locoman.scenarios.online import OnlinePlan
from locoman.tasks import PolygonObstacle
from locoman.tasks.limits import side_step_limits
from locoman.walking import PatternGenerator, StepTiming

BALL = np.array([2.0, 0.4, 0.10])
DRIFT = 0.05  # MAX_DRIFT: the envelope's largest landing error [m, rad]


@pytest.fixture(scope="module")
def robot():
    return Robot()


@pytest.fixture(scope="module")
def planner(robot):
    return FootstepPlanner(robot, step_margin=(0.005, 0.01))  # the runner's planner


@pytest.fixture(scope="module")
def plan(planner):
    plan = planner.plan(BALL, hand="right")
    assert plan.reached and plan.steps >= 6
    return plan


def walk(planner, plan, strategy, seed, slowdown=1.0, moved=None):
    """Walk ``plan`` with drift ``DRIFT`` and the planner ``slowdown``, the target moved to
    ``moved`` at the first landing if given: the landed footprints (the two start feet first)
    and the `OnlinePlan`."""
    replanner = Replanner(planner, plan, strategy=strategy, locked=1)
    feet = {f.side: f for f in plan.footsteps[:2]}
    g = PatternGenerator(
        feet["left"],
        feet["right"],
        zc=0.78,
        steps=plan.footsteps[2:],
        timing=StepTiming(),
        dt=0.005,
    )
    online = OnlinePlan(replanner, g, drift=StepDrift(DRIFT, seed=seed), slowdown=slowdown)
    landed = list(plan.footsteps[:2])
    limit = 3 * plan.steps + 10  # no endless walk
    while not g.finished:
        assert len(landed) < limit, "an endless walk"
        online.tick(g.time)
        in_flight = g.step_in_flight
        g.tick()
        if in_flight is not None and g.step_in_flight != in_flight:
            foot = g.plan[in_flight]  # where the generator put it: landing error included
            landed.append(foot)
            online.on_landed(g.time, in_flight, foot.side, foot.pose)
            if moved is not None and len(landed) == 3:
                online.set_target(moved)
    online.tick(g.time)  # the walk phase's last tick, as it sees the walk has ended
    return landed, online


@pytest.mark.parametrize("slowdown", [1.0, 10.0])
@pytest.mark.parametrize("strategy", ["full", "frozen"])
@pytest.mark.parametrize("seed", [1, 2, 3])
def test_each_step_is_commanded_within_the_limits_from_the_landed_stance_foot(
    robot, planner, plan, strategy, seed, slowdown
):
    landed, _ = walk(planner, plan, strategy, seed, slowdown)
    errors = StepDrift(DRIFT, seed=seed)  # the same landing errors, step by step
    assert len(landed) - 2 >= plan.steps - 2  # it walked
    tol = 1e-9
    for j in range(2, len(landed)):
        error = errors.displace(Footstep(landed[j].side, 0.0, 0.0, 0.0)).pose
        commanded = landed[j].pose - error  # the target before its landing error
        step = relative(landed[j - 1].pose, commanded)
        box = side_step_limits(robot.description.step_limits, landed[j].side)
        assert np.all(step >= box[:, 0] - tol) and np.all(step <= box[:, 1] + tol), (j, step)


def test_the_commanded_targets_are_recorded_and_the_drift_is_on_top(planner, plan):
    landed, online = walk(planner, plan, "full", 4)
    commanded = [online.commanded[i] for i in range(len(landed) - 2)]
    off = np.array([f.pose - c.pose for f, c in zip(landed[2:], commanded, strict=True)])
    assert np.abs(off).max() <= DRIFT + 1e-12  # the landing errors, within the drift
    assert np.abs(off).max() > 0.5 * DRIFT  # and there are some
    # the landed steps alone leave the limits: the drift is the disturbance absorbed
    limits = planner.robot.description.step_limits
    outside = 0
    for j in range(3, len(landed)):
        step = relative(landed[j - 1].pose, landed[j].pose)
        box = side_step_limits(limits, landed[j].side)
        outside += bool(np.any(step < box[:, 0]) or np.any(step > box[:, 1]))
    assert outside > 0


@pytest.mark.parametrize("strategy", ["full", "frozen"])
def test_a_plan_reaches_the_generator_after_the_slowdown_times_its_compute_time(
    planner, plan, strategy, monkeypatch
):
    dt = 0.005
    real = Replanner.replan

    def timed(self, **kwargs):  # 50 ms each, whatever the machine's load
        return dataclasses.replace(real(self, **kwargs), ms=50.0)

    monkeypatch.setattr(Replanner, "replan", timed)
    _, online = walk(planner, plan, strategy, 5, slowdown=10.0)
    applied = [r for r in online.records if r.applied_at is not None]
    assert applied
    for r in applied:
        due = r.t + 10.0 * r.ms / 1000
        assert due - 1e-9 <= r.applied_at < due + dt + 1e-9
    late = [r for r in online.records if r.detail.startswith("late")]
    assert all(r.applied_at is None and not r.accepted for r in late)


@pytest.mark.parametrize("ms", [100.0, 300.0])
def test_a_slow_planner_locks_the_steps_that_lift_off_before_its_plan_and_the_walk_follows(
    robot, planner, plan, ms, monkeypatch
):
    """Each replan takes ``ms`` of wall time, at 10 times: 1 to 3 s, one to four stepping
    periods. Locking the next footprint alone, every plan came after the step it was free to
    move had lifted off and was dropped: the walk went on to the old target. Planned from the
    footprints the walk will have taken when it arrives, it is applied, and the walk ends
    where the moved target is in reach."""
    real = Replanner.replan

    def slow(self, **kwargs):
        return dataclasses.replace(real(self, **kwargs), ms=ms)

    monkeypatch.setattr(Replanner, "replan", slow)
    moved = BALL + np.array([0.3, -0.4, 0.0])
    landed, online = walk(planner, plan, "full", 6, slowdown=10.0, moved=moved)
    applied = [r for r in online.records if r.applied_at is not None]
    assert applied  # (the first replan, with no delay measured yet, comes late)
    final = online.plan  # the plan walked to its end, re-rooted at every landing
    np.testing.assert_allclose(final.target, moved)
    assert final.hand_error < 0.1  # within the reach's correction of the last landing drifts
    last = {f.side: f for f in landed}
    stance = {f.side: f for f in final.footsteps[-2:]}
    for side in ("left", "right"):  # and the feet are where that plan put them
        assert np.abs(last[side].pose - stance[side].pose).max() <= DRIFT + 1e-9


def test_a_slow_frozen_planner_with_drift_and_a_moved_target_ends_its_walk(
    planner, plan, monkeypatch
):
    """``frozen`` at 10 times a 100 ms replan (1 s, more than a stepping period): plans
    dropped as late alternated with retries that added steps, and the walk went on without end
    (80 steps and more, class 9). Steps are added only for the target change; the drift's
    replans keep the plan's steps or fail, and the walk ends near the moved target."""
    real = Replanner.replan

    def slow(self, **kwargs):
        return dataclasses.replace(real(self, **kwargs), ms=100.0)

    monkeypatch.setattr(Replanner, "replan", slow)
    moved = BALL + np.array([0.3, -0.4, 0.0])
    _, online = walk(planner, plan, "frozen", 6, slowdown=10.0, moved=moved)
    applied = [r for r in online.records if r.applied_at is not None]
    assert applied  # the moved target was heard
    final = online.plan
    np.testing.assert_allclose(final.target, moved)
    assert final.hand_error < 0.1  # within the reach's correction (or a plan from the stance)


def test_a_plan_still_pending_when_the_walk_ends_is_recorded_as_dropped(planner, plan, monkeypatch):
    real, calls = Replanner.replan, []

    def slowest(self, **kwargs):  # 5 s each, 50 s at 10x: after the walk
        calls.append(self.locked)
        return dataclasses.replace(real(self, **kwargs), ms=5000.0)

    monkeypatch.setattr(Replanner, "replan", slowest)
    _, online = walk(planner, plan, "full", 7, slowdown=10.0)
    assert len(online.records) == len(calls) >= 2  # every replan made is recorded
    assert online.records[-1].detail == "late: the walk had ended"
    assert calls[-1] > 1  # the later ones planned ahead: they lost no step to lift-off


ALONG = PolygonObstacle(np.array([[0.3, 0.2], [2.4, 0.2], [2.4, 0.5], [0.3, 0.5]]), tall=True)
"""A tall wall along a walk to (2.2, 0.05), beside its left foot."""


@pytest.mark.parametrize("seed", range(1, 9))
def test_no_commanded_footprint_enters_an_obstacle_while_replans_are_refused(planner, seed):
    """docs/reliability.md, class 20: with every replan late (a planner 200 times slower),
    the walk goes on the executing plan re-rooted at each landing, which moves rigidly with
    the landing errors; seed 4 commanded a footprint 14.6 cm into the wall before
    `guarded_step`."""
    plan = planner.plan(np.array([2.2, 0.05, 0.10]), hand="right", obstacles=[ALONG])
    assert plan.reached
    _, online = walk(planner, plan, "full", seed, slowdown=200.0)
    gaps = [ALONG.clearance(f.pose, planner.sole)[0] for f in online.commanded.values()]
    assert min(gaps) >= 0.0, min(gaps)
