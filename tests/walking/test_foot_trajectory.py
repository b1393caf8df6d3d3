"""Swing-foot profiles: end conditions, clearance, derivatives."""

from __future__ import annotations

import numpy as np
import pytest

from locoman.walking import Footstep, swing_state

START = Footstep("left", 0.0, 0.1, 0.2)
TARGET = Footstep("left", 0.4, 0.15, 0.5)


def _state(tau: float):
    return swing_state(START, TARGET, tau=tau, duration=0.7, height=0.07)


def _vector(state, field: str) -> np.ndarray:
    angular = {"position": "yaw", "velocity": "yaw_rate", "acceleration": "yaw_acceleration"}
    return np.append(getattr(state, field), getattr(state, angular[field]))


@pytest.mark.parametrize(("tau", "foot"), [(0.0, START), (1.0, TARGET)])
def test_swing_starts_and_ends_on_the_footprints_at_rest(tau, foot):
    state = _state(tau)
    assert _vector(state, "position") == pytest.approx([foot.x, foot.y, 0.0, foot.yaw], abs=1e-15)
    assert np.all(_vector(state, "velocity") == 0.0)
    assert np.all(_vector(state, "acceleration") == 0.0)


def test_swing_reaches_the_clearance_at_mid_swing_and_stays_above_ground():
    heights = [_state(tau).position[2] for tau in np.linspace(0, 1, 101)]
    assert max(heights) == pytest.approx(0.07) and heights[50] == pytest.approx(0.07)
    assert min(heights) == 0.0 and all(h >= 0 for h in heights)
    assert _state(0.5).position[:2] == pytest.approx([0.2, 0.125])


@pytest.mark.parametrize("tau", [0.03, 0.2, 0.5, 0.77, 0.97])
def test_velocity_and_acceleration_are_the_derivatives_of_the_profile(tau):
    h = 1e-6  # in tau; time step h * 0.7 s
    for field, derivative in (("position", "velocity"), ("velocity", "acceleration")):
        slope = (_vector(_state(tau + h), field) - _vector(_state(tau - h), field)) / (2 * h * 0.7)
        assert slope == pytest.approx(_vector(_state(tau), derivative), rel=1e-6, abs=1e-7)


def test_jerk_also_vanishes_at_both_ends():
    # acceleration grows like tau^2 near lift-off and touch-down: a 7th-order profile
    for tau in (1e-3, 1 - 1e-3):
        assert np.abs(_vector(_state(tau), "acceleration")).max() < 1e-3
