"""Replayed replan compute times (`ComputeTimes`, `ReplanSettings.compute_ms`, ``locoman run
--replan-times``): a plan's delay follows the recorded time, so a run replays the same.

The walk runs on the pattern generator alone (`test_step_commands.walk`'s harness)."""

import json

import numpy as np
import pytest

from locoman import cli
from locoman.cli.replan_times import read_replan_times
from locoman.errors import InvalidInput
from locoman.planning import FootstepPlanner, Replanner
from locoman.robots import Robot
from locoman.scenarios import ReplanSettings, StepDrift
from locoman.scenarios.online import ComputeTimes, OnlinePlan
from locoman.walking import PatternGenerator, StepTiming

DT = 0.005
DRIFT = 0.03  # [m, rad]


@pytest.fixture(scope="module")
def planner():
    return FootstepPlanner(Robot(), step_margin=(0.005, 0.01))  # the runner's planner


@pytest.fixture(scope="module")
def plan(planner):
    plan = planner.plan(np.array([1.8, -0.5, 0.10]), hand="right")
    assert plan.reached and plan.steps >= 4
    return plan


def walk(planner, plan, times, slowdown):
    """Walk ``plan`` under drift with ``times`` (`ComputeTimes`): the landed footprints and the
    replans' records."""
    replanner = Replanner(planner, plan, strategy="full", locked=1)
    feet = {f.side: f for f in plan.footsteps[:2]}
    g = PatternGenerator(
        feet["left"], feet["right"], zc=0.78, steps=plan.footsteps[2:], timing=StepTiming(), dt=DT
    )
    drift = StepDrift(DRIFT, seed=2)
    online = OnlinePlan(replanner, g, drift=drift, slowdown=slowdown, times=times)
    landed = []
    while not g.finished:
        assert len(landed) < 3 * plan.steps + 10, "an endless walk"
        online.tick(g.time)
        in_flight = g.step_in_flight
        g.tick()
        if in_flight is not None and g.step_in_flight != in_flight:
            foot = g.plan[in_flight]
            landed.append(foot.pose)
            online.on_landed(g.time, in_flight, foot.side, foot.pose)
    return np.array(landed), online.records


def test_compute_times_give_the_record_then_the_measured_time():
    times = ComputeTimes([12.0, 0.0])
    assert [times.count(5.0), times.count(5.0), times.count(7.5)] == [12.0, 0.0, 7.5]
    assert ComputeTimes().count(3.0) == 3.0


@pytest.mark.parametrize("bad", [(-1.0,), (float("nan"),), (float("inf"),)])
def test_replan_settings_refuse_a_compute_time_that_is_no_duration(bad):
    with pytest.raises(InvalidInput, match="replan compute times must be finite and >= 0 ms"):
        ReplanSettings(compute_ms=bad)


def test_a_replayed_walk_counts_the_recorded_times_and_walks_the_same(planner, plan):
    slowdown = 5.0
    recorded = [90.0, 20.0, 150.0, 10.0] * 5
    first, records = walk(planner, plan, ComputeTimes(recorded), slowdown)
    assert [r.ms for r in records] == recorded[: len(records)]  # every replan counted in turn
    applied = [r for r in records if r.applied_at is not None]
    assert applied, "no plan reached the generator"
    for r in applied:  # each due after slowdown times its recorded time, at the next period
        delay = slowdown * r.ms / 1000
        assert delay - 1e-9 <= r.applied_at - r.t <= delay + DT + 1e-9, r
    again, records_again = walk(planner, plan, ComputeTimes(recorded), slowdown)
    assert np.array_equal(first, again)  # the same landings, bit for bit
    assert [(r.t, r.accepted, r.applied_at) for r in records] == [
        (r.t, r.accepted, r.applied_at) for r in records_again
    ]


def test_a_replayed_time_beyond_a_stepping_period_makes_the_plan_late(planner, plan):
    _, records = walk(planner, plan, ComputeTimes([400.0] * 40), 10.0)  # 4 s each
    assert records[0].detail.startswith("late: step")  # the first, planned unlocked, is late
    assert all(r.applied_at is None or r.applied_at - r.t >= 4.0 - 1e-9 for r in records)


def test_replan_times_are_read_from_a_run_or_a_sweeps_line(tmp_path):
    replans = [{"ms": 800.0}, {"ms": 12.5}, {"ms": 3}]
    run = tmp_path / "run.json"
    run.write_text(json.dumps({"replans": replans}))
    assert read_replan_times(str(run)) == (12.5, 3.0)  # the initial plan's left out
    lines = [{"index": 0, "replans": [{"ms": 1.0}]}, {"index": 7, "replans": replans}]
    sweep = tmp_path / "runs.jsonl"
    sweep.write_text("".join(json.dumps(line) + "\n" for line in lines))
    assert read_replan_times(f"{sweep}:7") == (12.5, 3.0)
    assert read_replan_times(f"{sweep}:0") == ()


@pytest.mark.parametrize(
    ("content", "suffix", "message"),
    [
        (None, "", "no file"),
        ("not json", "", "is not a run's JSON"),
        ('{"index": 1, "replans": [{"ms": 1}]}\n', ":2", "has no run with index 2"),
        ('{"trace": []}', "", "has no 'replans' list"),
        ('{"replans": [{"ms": 1}, {"t": 2}]}', "", "has no number 'ms'"),
    ],
)
def test_run_refuses_replan_times_it_cannot_read(tmp_path, capsys, content, suffix, message):
    path = tmp_path / "run.json"
    if content is not None:
        path.write_text(content)
    argv = ["run", "wall", "--sim", "kinematic", "--replan-times", f"{path}{suffix}"]
    assert cli.main(argv) == cli.EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1
