"""Planar geometry (`locoman.geometry`): poses, rotations, stances and the one `Footstep`."""

import math

import numpy as np
import pytest

from locoman.errors import InvalidInput, UnknownChoice
from locoman.geometry import (
    S2,
    Footstep,
    compose,
    other_side,
    relative,
    rot2,
    stance_midpoint,
    wrap_angle,
    yaw_rotation,
)


def test_compose_and_relative_are_inverse():
    rng = np.random.default_rng(0)
    for _ in range(20):
        a = rng.normal(size=3)
        b = rng.normal(size=3)
        step = relative(a, b)
        c = compose(a, step)
        np.testing.assert_allclose(c[:2], b[:2], atol=1e-12)
        assert abs(wrap_angle(c[2] - b[2])) < 1e-12


@pytest.mark.parametrize("angle", [-7.0, -math.pi, -1.0, 0.0, 2.5, math.pi, 9.0])
def test_wrap_angle_lands_in_the_half_open_interval_on_the_same_direction(angle):
    wrapped = wrap_angle(angle)
    assert -math.pi <= wrapped < math.pi
    assert math.cos(wrapped) == pytest.approx(math.cos(angle), abs=1e-12)
    assert math.sin(wrapped) == pytest.approx(math.sin(angle), abs=1e-12)


def test_rotations_are_orthonormal_and_their_derivative_is_s2():
    for yaw in np.linspace(-3.0, 3.0, 7):
        R = rot2(float(yaw))
        np.testing.assert_allclose(R.T @ R, np.eye(2), atol=1e-15)
        assert np.linalg.det(R) == pytest.approx(1.0)
        np.testing.assert_array_equal(yaw_rotation(float(yaw))[:2, :2], R)
        np.testing.assert_array_equal(yaw_rotation(float(yaw))[2], [0.0, 0.0, 1.0])
        h = 1e-6
        dR = (rot2(float(yaw) + h) - rot2(float(yaw) - h)) / (2 * h)
        np.testing.assert_allclose(dR, S2 @ R, atol=1e-9)


def test_stance_midpoint_heading_is_the_circular_mean_of_the_two_headings():
    rng = np.random.default_rng(1)
    for _ in range(50):
        a, b = rng.uniform(-4.0, 4.0, size=(2, 3))
        if abs(wrap_angle(b[2] - a[2])) > 3.0:  # the mean of opposite headings is undefined
            continue
        stance = stance_midpoint(a, b)
        mean = math.atan2(math.sin(a[2]) + math.sin(b[2]), math.cos(a[2]) + math.cos(b[2]))
        assert abs(wrap_angle(stance[2] - mean)) < 1e-12
        np.testing.assert_allclose(stance[:2], (a[:2] + b[:2]) / 2, atol=1e-15)


def test_footstep_moved_is_compose_and_at_round_trips_the_pose():
    step = Footstep("left", 0.3, -0.2, 0.7)
    moved = step.moved(0.25, 0.1, -0.2, side="right")
    np.testing.assert_allclose(moved.pose, compose(step.pose, np.array([0.25, 0.1, -0.2])))
    assert moved.side == "right"
    assert Footstep.at("left", step.pose) == step
    assert step.to_dict() == {"side": "left", "x": 0.3, "y": -0.2, "yaw": 0.7}
    assert other_side("left") == "right" and other_side("right") == "left"


def test_footstep_rejects_an_unknown_side_and_non_finite_numbers():
    with pytest.raises(UnknownChoice, match="unknown side 'middle'; valid: left, right"):
        Footstep("middle", 0.0, 0.0)  # type: ignore[arg-type]
    with pytest.raises(InvalidInput, match=r"footstep y must be a finite number \[m\], got nan"):
        Footstep("left", 0.0, math.nan)
    with pytest.raises(InvalidInput, match=r"footstep yaw must be a finite number \[rad\]"):
        Footstep.at("right", np.array([0.0, 0.0, math.inf]))
