"""Walks generated from standing to stop: balance, tracking, feet, continuity."""

from __future__ import annotations

import math

import numpy as np
import pytest

from locoman.errors import InvalidInput
from locoman.walking import (
    Footstep,
    PatternGenerator,
    StepTiming,
    WalkTrajectory,
    generate_walk,
    zmp_reference,
)

from ._support import LEFT, RIGHT, WALKS, ZC, support_margins

DT = 0.005


@pytest.fixture(scope="module", params=sorted(WALKS))
def walk(request) -> tuple[str, WalkTrajectory]:
    generator = PatternGenerator(LEFT, RIGHT, zc=ZC, steps=WALKS[request.param])
    return request.param, generate_walk(generator, settle=1.0)


def _cart_table_zmp(trajectory: WalkTrajectory) -> np.ndarray:
    return trajectory.com[:, :2] - ZC / 9.81 * trajectory.com_acceleration[:, :2]


def test_cart_table_zmp_stays_in_the_support_polygon_and_near_the_reference(walk):
    name, trajectory = walk
    zmp = _cart_table_zmp(trajectory)
    assert zmp == pytest.approx(trajectory.zmp, abs=1e-12)
    assert support_margins(trajectory, zmp).min() > 0.0, name
    assert np.linalg.norm(zmp - trajectory.zmp_ref, axis=1).max() < 0.02, name


def test_reference_is_the_offline_zmp_reference(walk):
    name, trajectory = walk
    offline = zmp_reference(LEFT, RIGHT, WALKS[name])
    assert trajectory.zmp_ref[: len(offline)] == pytest.approx(offline, abs=1e-15)


def test_starts_at_rest_above_the_feet_and_stops_in_double_support_between_them(walk):
    name, trajectory = walk
    assert trajectory.com[0] == pytest.approx([0.0, 0.0, ZC])
    assert np.all(trajectory.com_velocity[0] == 0) and np.all(trajectory.com_acceleration[0] == 0)
    last_two = {s.side: s for s in WALKS[name][-2:]}
    between = (last_two["left"].position + last_two["right"].position) / 2
    assert trajectory.support[-1] == "double" and trajectory.step[-1] == -1
    assert trajectory.zmp_ref[-1] == pytest.approx(between, abs=1e-12)
    end = np.searchsorted(trajectory.t, trajectory.t[-1] - 1.0)  # when the generator finished
    assert np.linalg.norm(trajectory.com[end, :2] - between) < 0.005, name
    assert np.linalg.norm(trajectory.com[-1, :2] - between) < 5e-4, name
    assert np.linalg.norm(trajectory.com_velocity[-1]) < 2e-3, name


def test_phases_alternate_and_every_step_flies_once(walk):
    name, trajectory = walk
    steps = WALKS[name]
    flights = [i for i in range(len(steps)) if np.any(trajectory.step == i)]
    assert flights == list(range(len(steps)))
    for i, step in enumerate(steps):
        in_flight = trajectory.step == i
        assert np.count_nonzero(in_flight) == 140  # 0.7 s single support
        stance = "right" if step.side == "left" else "left"
        assert set(trajectory.support[in_flight]) == {stance}
    assert set(trajectory.support[trajectory.step == -1]) == {"double"}


def test_swing_feet_land_on_their_footprints_at_rest_and_stance_feet_stay(walk):
    name, trajectory = walk
    feet = {"left": trajectory.left, "right": trajectory.right}
    for i, step in enumerate(WALKS[name]):
        samples = np.flatnonzero(trajectory.step == i)
        swing, stance = feet[step.side], feet["right" if step.side == "left" else "left"]
        lift_off, touch_down = samples[0], samples[-1] + 1
        landed = swing.position[touch_down]
        assert np.linalg.norm(landed - [step.x, step.y, 0.0]) < 1e-3, (name, i)
        assert math.remainder(swing.yaw[touch_down] - step.yaw, 2 * math.pi) == pytest.approx(0)
        for state in (lift_off - 1, lift_off, touch_down - 1, touch_down):
            assert np.linalg.norm(swing.velocity[state]) < 1e-4, (name, i, state)
            assert np.linalg.norm(swing.acceleration[state]) < 0.05, (name, i, state)
            assert abs(swing.yaw_rate[state]) < 1e-4
        in_air = swing.position[samples[1:], 2]
        assert in_air.min() > 0.0 and in_air.max() == pytest.approx(0.07, abs=1e-4)
        still = stance.position[samples[0] - 1 : touch_down + 1]
        assert np.all(still == still[0]) and np.all(still[:, 2] == 0.0)


def test_foot_trajectories_are_continuous_to_the_acceleration(walk):
    name, trajectory = walk
    for foot in (trajectory.left, trajectory.right):
        pose = np.column_stack([foot.position, foot.yaw])
        velocity = np.column_stack([foot.velocity, foot.yaw_rate])
        acceleration = np.column_stack([foot.acceleration, foot.yaw_acceleration])
        # central differences match the reported derivatives everywhere (no jumps, no kinks)
        for value, derivative, tolerance in ((pose, velocity, 2e-3), (velocity, acceleration, 0.1)):
            slope = (value[2:] - value[:-2]) / (2 * DT)
            assert np.abs(slope - derivative[1:-1]).max() < tolerance, name
        assert np.abs(np.diff(acceleration, axis=0)).max() < 1.0, name  # jerk < 200 m/s³


def test_com_is_continuous(walk):
    _, trajectory = walk
    c, v, a = trajectory.com, trajectory.com_velocity, trajectory.com_acceleration
    # exact integration of a jerk held over dt
    jerk = np.diff(a, axis=0) / DT
    assert c[1:] == pytest.approx(c[:-1] + v[:-1] * DT + a[:-1] * DT**2 / 2 + jerk * DT**3 / 6)
    assert v[1:] == pytest.approx(v[:-1] + a[:-1] * DT + jerk * DT**2 / 2)
    assert np.abs(jerk).max() < 100.0  # m/s³: walking needs ~50, a kick would be ~1000


def test_generator_reports_its_progress():
    steps = WALKS["backward"]
    generator = PatternGenerator(LEFT, RIGHT, zc=ZC, steps=steps, com_height=0.78)
    assert generator.remaining_steps == steps and not generator.finished
    assert generator.footprints == (LEFT, RIGHT, *steps)
    assert generator.sample().com[2] == 0.78
    while generator.step_in_flight is None:
        generator.tick()
    assert generator.time == pytest.approx(1.4)  # start_delay + initial_double_support
    assert generator.step_in_flight == 0 and generator.first_modifiable == 1
    assert generator.remaining_steps == steps and generator.plan == steps
    while generator.step_in_flight == 0:
        generator.tick()
    assert generator.remaining_steps == steps[1:] and generator.footprints[0] == steps[0]
    assert "support=double, 4 of 5 steps remaining" in repr(generator)
    while not generator.finished:
        generator.tick()
    assert generator.remaining_steps == () and generator.time == pytest.approx(
        1.4 + 5 * 0.8 - 0.1 + 1.0
    )


def test_yaw_stays_continuous_and_same_side_steps_keep_the_support():
    # a step given a whole turn more is taken the short way; two left steps in a row
    steps = (
        Footstep("left", 0.1, 0.095),
        Footstep("left", 0.2, 0.095, 2 * math.pi + 0.1),
        Footstep("right", 0.2, -0.095, 0.1),
    )
    trajectory = generate_walk(PatternGenerator(LEFT, RIGHT, zc=ZC, steps=steps))
    assert np.abs(np.diff(trajectory.left.yaw)).max() < 0.002
    assert trajectory.left.yaw[-1] == pytest.approx(0.1)
    assert set(trajectory.support[trajectory.step <= 1]) == {"double", "right"}
    assert support_margins(trajectory, trajectory.zmp).min() > 0.0


def test_trajectory_needs_samples():
    with pytest.raises(InvalidInput) as error:
        WalkTrajectory.from_samples([], footprints=(LEFT, RIGHT), zc=ZC)
    assert str(error.value) == "a trajectory needs at least one sample"


def test_standing_generator_is_finished_and_holds_still():
    generator = PatternGenerator(LEFT, RIGHT, zc=ZC)
    assert generator.finished
    for _ in range(10):
        sample = generator.tick()
    assert np.all(sample.com[:2] == 0.0) and np.all(sample.com_acceleration == 0.0)
    assert sample.support == "double" and sample.step is None


def test_walk_far_from_the_origin_is_the_same_walk_translated():
    # the reference held past the window keeps the law translation invariant
    offset = np.array([30.0, -20.0])
    moved = [Footstep(s.side, s.x + offset[0], s.y + offset[1], s.yaw) for s in WALKS["forward"]]
    left, right = (Footstep(f.side, f.x + offset[0], f.y + offset[1]) for f in (LEFT, RIGHT))
    near = generate_walk(PatternGenerator(LEFT, RIGHT, zc=ZC, steps=WALKS["forward"]))
    far = generate_walk(PatternGenerator(left, right, zc=ZC, steps=moved))
    assert far.com[:, :2] - offset == pytest.approx(near.com[:, :2], abs=1e-6)


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        ({"left": RIGHT}, f"left must be a Footstep with side 'left', got {RIGHT!r}"),
        ({"right": (0.0, -0.1)}, "right must be a Footstep with side 'right', got (0.0, -0.1)"),
        ({"zc": -0.8}, "zc must be positive [m], got -0.8"),
        ({"com_height": 0.0}, "com_height must be positive [m], got 0.0"),
        ({"dt": 0.0}, "dt must be positive [s], got 0.0"),
        ({"horizon": 0.001}, "horizon (0.001 s) must be at least dt (0.005 s)"),
        (
            {"timing": StepTiming(single_support=0.7), "dt": 0.03},
            "single_support (0.7 s) must be a multiple of dt (0.03 s)",
        ),
        ({"steps": [LEFT, (0.1, 0.1)]}, "steps[1] must be a Footstep, got (0.1, 0.1)"),
    ],
)
def test_bad_generator_input_is_rejected(arguments, message):
    parameters = {"left": LEFT, "right": RIGHT, "zc": ZC} | arguments
    with pytest.raises(InvalidInput) as error:
        PatternGenerator(parameters.pop("left"), parameters.pop("right"), **parameters)
    assert str(error.value) == message
