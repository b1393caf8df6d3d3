"""The ZMP reference of a footstep sequence."""

from __future__ import annotations

import numpy as np
import pytest

from locoman.walking import StepTiming, zmp_reference

from ._support import LEFT, RIGHT, WALKS


def test_zmp_reference_follows_the_support_feet():
    steps = WALKS["forward"]
    dt, timing = 0.005, StepTiming()
    zmp = zmp_reference(LEFT, RIGHT, steps, timing=timing, dt=dt)
    delay, shift = 120, 160  # samples of start_delay, initial_double_support
    single, double = 140, 20
    assert len(zmp) == delay + shift + len(steps) * (single + double) - double + 200 + 1
    assert np.all(zmp[: delay + 1] == 0.0)  # held between the feet
    stance = {"left": LEFT, "right": RIGHT}
    start = delay + shift
    for step in steps:
        support = stance["right" if step.side == "left" else "left"]
        assert zmp[start : start + single] == pytest.approx(
            np.tile(support.position, (single, 1))
        ), step
        stance[step.side] = step
        start += single + double
    start -= double  # the final double support: shift in `double`, then hold
    assert zmp[start + double :] == pytest.approx(np.tile([2.0, 0.0], (200 - double + 1, 1)))


def test_zmp_reference_moves_smoothly_in_double_support():
    zmp = zmp_reference(LEFT, RIGHT, WALKS["forward"])
    shift, samples = np.hypot(0.2, 0.19), 20  # foot to foot in one double support
    speed = np.linalg.norm(np.diff(zmp, axis=0), axis=1)
    curvature = np.linalg.norm(np.diff(zmp, 2, axis=0), axis=1)
    # a cubic shift: peak speed 1.5x the mean, bounded second difference (a linear ramp would
    # kink by shift / samples = 0.0138 m at both ends of every double support)
    assert speed.max() == pytest.approx(1.5 * shift / samples, rel=0.01)
    assert curvature.max() <= 6 * shift / samples**2 + 1e-12


def test_standing_reference_stays_between_the_feet():
    zmp = zmp_reference(LEFT, RIGHT, ())
    assert zmp.tolist() == [[0.0, 0.0]]  # one sample: nothing to walk
