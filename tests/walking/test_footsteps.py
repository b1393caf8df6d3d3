"""Footsteps, regular walks made of them, and step timing."""

from __future__ import annotations

import math

import numpy as np
import pytest

from locoman.errors import InvalidInput
from locoman.walking import Footstep, StepTiming, walk_footsteps

from ._support import LEFT, RIGHT, WALKS


def test_footstep_normalizes_numbers_and_moves_in_its_own_frame():
    step = Footstep("left", np.float64(1.0), 2, yaw=math.pi / 2)
    assert type(step.y) is float
    moved = step.moved(0.1, 0.2, 0.3)
    assert (moved.x, moved.y, moved.yaw) == pytest.approx((0.8, 2.1, math.pi / 2 + 0.3))
    assert moved.side == "left" and step.moved(0, 0, 0, side="right").side == "right"


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        (("up", 0.0, 0.0), "unknown side 'up'; valid: left, right"),
        (("left", math.nan, 0.0), "footstep x must be a finite number [m], got nan"),
        (("right", 0.0, math.inf), "footstep y must be a finite number [m], got inf"),
        (("left", 0.0, 0.0, None), "footstep yaw must be a finite number [rad], got None"),
        (("left", True, 0.0), "footstep x must be a finite number [m], got True"),
    ],
)
def test_bad_footsteps_are_rejected(arguments, message):
    with pytest.raises(InvalidInput) as error:
        Footstep(*arguments)
    assert str(error.value) == message


def test_forward_walk_alternates_and_closes_side_by_side():
    steps = WALKS["forward"]
    assert len(steps) == 11  # 10 steps and the closing one
    assert [s.side for s in steps] == ["left", "right"] * 5 + ["left"]
    assert [s.x for s in steps] == pytest.approx([0.2 * (i + 1) for i in range(10)] + [2.0])
    assert all(s.y == pytest.approx(0.095 if s.side == "left" else -0.095) for s in steps)


def test_backward_walk_closes_and_sideways_walk_never_narrows_the_stance():
    backward = WALKS["backward"]
    assert [s.x for s in backward] == pytest.approx([-0.15, -0.3, -0.45, -0.6, -0.6])
    sideways = WALKS["sideways"]
    assert len(sideways) == 6 and sideways[0].side == "left"
    feet = {"left": LEFT, "right": RIGHT}
    for step in sideways:
        feet[step.side] = step
        assert 0.19 - 1e-12 <= feet["left"].y - feet["right"].y <= 0.29 + 1e-12
    assert feet["left"].y == pytest.approx(0.395) and feet["right"].y == pytest.approx(0.205)


def test_turn_in_place_reaches_90_degrees_with_bounded_relative_yaw():
    steps = WALKS["turn"]
    feet = {"left": LEFT, "right": RIGHT}
    for step in steps:
        feet[step.side] = step
        assert 0.0 <= feet["left"].yaw - feet["right"].yaw <= math.pi / 8 + 1e-12
    assert feet["left"].yaw == pytest.approx(math.pi / 2)
    assert feet["right"].yaw == pytest.approx(math.pi / 2)
    # turning about the midpoint: the feet end at (-+0.095, 0)
    assert (feet["left"].x, feet["left"].y) == pytest.approx((-0.095, 0.0))
    assert (feet["right"].x, feet["right"].y) == pytest.approx((0.095, 0.0))


def test_walk_turning_right_starts_with_the_right_foot():
    steps = walk_footsteps(LEFT, RIGHT, 2, dyaw=-0.2)
    assert [s.side for s in steps] == ["right", "left"]
    assert steps[0].yaw == pytest.approx(-0.4) and steps[1].yaw == pytest.approx(-0.4)


def test_timing_converts_to_samples():
    ticks = StepTiming().ticks(0.005)
    assert (ticks.single, ticks.double, ticks.initial, ticks.final, ticks.delay) == (
        140,
        20,
        160,
        200,
        120,
    )


@pytest.mark.parametrize(
    ("arguments", "dt", "message"),
    [
        ({"single_support": 0.0}, 0.005, "single_support must be positive [s], got 0.0"),
        (
            {"double_support": math.nan},
            0.005,
            "double_support must be a finite number [s], got nan",
        ),
        ({"start_delay": -0.1}, 0.005, "start_delay must be >= 0 [s], got -0.1"),
        ({"swing_height": -0.01}, 0.005, "swing_height must be >= 0 [m], got -0.01"),
        (
            {"final_double_support": 0.05},
            0.005,
            "final_double_support (0.05 s) must be at least double_support (0.1 s)",
        ),
        (
            {"single_support": 0.703},
            0.005,
            "single_support (0.703 s) must be a multiple of dt (0.005 s)",
        ),
        ({}, 0.0, "dt must be positive [s], got 0.0"),
    ],
)
def test_bad_timing_is_rejected(arguments, dt, message):
    with pytest.raises(InvalidInput) as error:
        StepTiming(**arguments).ticks(dt)
    assert str(error.value) == message


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        ({"n_steps": -1}, "n_steps must be an integer >= 0, got -1"),
        ({"n_steps": 2.0}, "n_steps must be an integer >= 0, got 2.0"),
        ({"n_steps": 2, "first": "middle"}, "unknown side 'middle'; valid: left, right"),
    ],
)
def test_bad_walk_requests_are_rejected(arguments, message):
    with pytest.raises(InvalidInput) as error:
        walk_footsteps(LEFT, RIGHT, **arguments)
    assert str(error.value) == message
    assert walk_footsteps(LEFT, RIGHT, 0, dx=0.2) == ()
