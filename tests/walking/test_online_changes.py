"""Footstep changes while walking: continuity, balance, what is locked."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace
from functools import cache

import numpy as np
import pytest

from locoman.errors import InvalidInput
from locoman.walking import Footstep, PatternGenerator, WalkTrajectory, walk_footsteps

from ._support import LEFT, RIGHT, WALKS, ZC, support_margins

DT = 0.005
STEPS = WALKS["forward"]  # step i lifts off at 1.4 + 0.8 i s and lands 0.7 s later


def _tick(time: float) -> int:
    return round(time / DT)


def _run(
    generator: PatternGenerator, changes: dict[int, Callable[[PatternGenerator], None]]
) -> WalkTrajectory:
    """Walk to the end plus 1 s, calling changes[k] before the tick that leaves sample k."""
    samples = [generator.sample()]
    settle = _tick(1.0)
    while not generator.finished or settle:
        k = round(generator.time / DT)
        if k in changes:
            changes[k](generator)
        settle -= generator.finished
        samples.append(generator.tick())
    return WalkTrajectory.from_samples(samples, footprints=generator.footprints, zc=ZC)


@cache
def _baseline() -> WalkTrajectory:
    return _run(PatternGenerator(LEFT, RIGHT, zc=ZC, steps=STEPS), {})


def _assert_balanced_and_continuous(trajectory: WalkTrajectory, *, tracking: float = 0.02) -> None:
    assert support_margins(trajectory, trajectory.zmp).min() > 0.0
    assert np.linalg.norm(trajectory.zmp - trajectory.zmp_ref, axis=1).max() < tracking
    c, v, a = trajectory.com, trajectory.com_velocity, trajectory.com_acceleration
    jerk = np.diff(a, axis=0) / DT
    assert np.abs(jerk).max() < 100.0  # m/s³: no kick at the changes
    assert c[1:] == pytest.approx(c[:-1] + v[:-1] * DT + a[:-1] * DT**2 / 2 + jerk * DT**3 / 6)
    assert v[1:] == pytest.approx(v[:-1] + a[:-1] * DT + jerk * DT**2 / 2)


def _assert_stops_between(trajectory: WalkTrajectory, left: Footstep, right: Footstep) -> None:
    between = (left.position + right.position) / 2
    assert trajectory.support[-1] == "double"
    assert trajectory.zmp_ref[-1] == pytest.approx(between, abs=1e-12)
    assert np.linalg.norm(trajectory.com[-1, :2] - between) < 1e-3
    assert trajectory.left.position[-1, :2] == pytest.approx(left.position, abs=1e-12)
    assert trajectory.right.position[-1, :2] == pytest.approx(right.position, abs=1e-12)


@pytest.mark.parametrize(
    "when",
    [
        1.4 + 0.8 * 4 + 0.35,  # mid-swing of step 4
        1.4 + 0.8 * 5 - 0.005,  # last sample before step 5 lifts off
    ],
)
@pytest.mark.parametrize(("dx", "dy"), [(0.1, 0.0), (0.0, -0.1), (-0.1, 0.0)])
def test_moving_a_pending_step_by_10_cm_keeps_the_com_continuous_and_balanced(when, dx, dy):
    moved = replace(STEPS[5], x=STEPS[5].x + dx, y=STEPS[5].y + dy)
    baseline = _baseline()
    changed = _run(
        PatternGenerator(LEFT, RIGHT, zc=ZC, steps=STEPS),
        {_tick(when): lambda generator: generator.set_step(5, moved)},
    )
    k = _tick(when)
    assert changed.com[: k + 1] == pytest.approx(baseline.com[: k + 1], abs=0)  # past kept
    assert np.abs(changed.com[k + 1 :] - baseline.com[k + 1 :]).max() > 1e-3  # future changed
    _assert_balanced_and_continuous(changed)
    landing = np.flatnonzero(changed.step == 5)[-1] + 1
    assert changed.right.position[landing] == pytest.approx([moved.x, moved.y, 0.0], abs=1e-12)
    assert np.all(changed.right.velocity[landing] == 0.0)


def test_steps_in_flight_or_landed_are_locked():
    generator = PatternGenerator(LEFT, RIGHT, zc=ZC, steps=STEPS)
    while generator.time < 1.4 + 0.8 * 3 + 0.1:
        generator.tick()
    assert generator.step_in_flight == 3 and generator.first_modifiable == 4
    before = (generator.plan, generator.sample().com)
    for change, message in (
        (
            lambda: generator.set_step(3, replace(STEPS[3], x=1.0)),
            "step 3 is in flight (lift-off at t = 3.800 s) and locked; "
            "only steps from index 4 on may change",
        ),
        (
            lambda: generator.replace_steps(1, STEPS[1:]),
            "step 1 is already landed and locked; only steps from index 4 on may change",
        ),
        (
            lambda: generator.remove_steps(8),
            "step 3 is in flight (lift-off at t = 3.800 s) and locked; "
            "only steps from index 4 on may change",
        ),
    ):
        with pytest.raises(InvalidInput) as error:
            change()
        assert str(error.value) == message
    assert generator.plan == before[0] and np.all(generator.sample().com == before[1])
    generator.set_step(4, replace(STEPS[4], x=STEPS[4].x + 0.05))  # the next one is free
    assert generator.plan[4].x == pytest.approx(STEPS[4].x + 0.05)


def test_steps_appended_while_walking_are_walked():
    extra = (Footstep("right", 2.2, -0.095), Footstep("left", 2.2, 0.095))
    trajectory = _run(
        PatternGenerator(LEFT, RIGHT, zc=ZC, steps=STEPS),
        {_tick(5.0): lambda generator: generator.append_steps(extra)},
    )
    _assert_balanced_and_continuous(trajectory)
    assert set(trajectory.step) == set(range(len(STEPS) + 2)) | {-1}
    _assert_stops_between(trajectory, extra[1], extra[0])


def test_steps_appended_after_stopping_start_a_new_walk_from_standing():
    first, second = WALKS["backward"], WALKS["forward"]
    generator = PatternGenerator(LEFT, RIGHT, zc=ZC, steps=first)
    while not generator.finished:
        generator.tick()
    k = round(generator.time / DT)
    left, right = generator.footprints
    restart = tuple(replace(s, x=s.x - 0.6) for s in second)
    trajectory = _run(generator, {k: lambda g: g.append_steps(restart)})
    _assert_balanced_and_continuous(trajectory)
    # the ZMP holds for start_delay, then shifts over initial_double_support
    assert np.all(trajectory.zmp_ref[: _tick(0.6) + 1] == trajectory.zmp_ref[0])
    assert trajectory.zmp_ref[_tick(0.6) + 2, 1] < trajectory.zmp_ref[0, 1]  # to the right
    assert trajectory.step[_tick(1.4)] == len(first)
    _assert_stops_between(trajectory, restart[-1], restart[-2])
    assert (left, right) == (first[-1], first[-2])


def test_removing_steps_at_the_end_stops_early_between_the_last_feet():
    trajectory = _run(
        PatternGenerator(LEFT, RIGHT, zc=ZC, steps=STEPS),
        {_tick(3.0): lambda generator: generator.remove_steps(6)},
    )
    _assert_balanced_and_continuous(trajectory)
    assert trajectory.step.max() == 4
    _assert_stops_between(trajectory, STEPS[4], STEPS[3])


def test_removing_every_pending_step_in_double_support_stops_there():
    # the ZMP completes its shift to the next support foot, holds there, then goes back between
    # the feet: a stop of a 0.25 m/s walk with 0.65 s notice, so the ZMP strays from its
    # reference (up to 4.4 cm), inside the double support polygon
    change = 1.4 + 0.8 * 2 - 0.05
    trajectory = _run(
        PatternGenerator(LEFT, RIGHT, zc=ZC, steps=STEPS),
        {_tick(change): lambda generator: generator.replace_steps(2, ())},
    )
    _assert_balanced_and_continuous(trajectory, tracking=0.05)
    assert trajectory.step.max() == 1
    hold = (trajectory.t >= change + 0.05) & (trajectory.t <= change + 0.65)
    assert trajectory.zmp_ref[hold] == pytest.approx(np.tile(STEPS[1].position, (121, 1)))
    _assert_stops_between(trajectory, STEPS[0], STEPS[1])


def test_changing_the_first_side_while_the_zmp_is_held_restarts_the_hold():
    # the start DS holds the ZMP for 0.6 s; a change of direction at 0.3 s holds 0.6 s more.
    # The CoM had begun to lean toward the right foot: turning it back takes the ZMP 2.5 cm off
    # its reference, well inside the double support polygon
    mirrored = walk_footsteps(LEFT, RIGHT, 4, dx=0.2, first="right")
    trajectory = _run(
        PatternGenerator(LEFT, RIGHT, zc=ZC, steps=STEPS),
        {_tick(0.3): lambda generator: generator.replace_steps(0, mirrored)},
    )
    _assert_balanced_and_continuous(trajectory, tracking=0.03)
    assert np.all(trajectory.zmp_ref[: _tick(0.9) + 1] == 0.0)
    assert trajectory.zmp_ref[_tick(1.7)] == pytest.approx(LEFT.position)
    assert np.flatnonzero(trajectory.step == 0)[0] == _tick(1.7)
    assert trajectory.support[_tick(1.7)] == "left"
    _assert_stops_between(trajectory, mirrored[-2], mirrored[-1])


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (lambda g: g.replace_steps(12, ()), "first must be in [0, 11] (the plan's length), got 12"),
        (lambda g: g.replace_steps(-1, ()), "first must be in [0, 11] (the plan's length), got -1"),
        (lambda g: g.set_step(11, LEFT), "step index must be in [0, 11), got 11"),
        (lambda g: g.set_step(1.0, LEFT), "step index must be in [0, 11), got 1.0"),
        (lambda g: g.remove_steps(12), "count must be in [0, 11], got 12"),
        (lambda g: g.append_steps([None]), "steps[0] must be a Footstep, got None"),
    ],
)
def test_bad_changes_are_rejected(change, message):
    generator = PatternGenerator(LEFT, RIGHT, zc=ZC, steps=STEPS)
    with pytest.raises(InvalidInput) as error:
        change(generator)
    assert str(error.value) == message
    assert generator.plan == STEPS
