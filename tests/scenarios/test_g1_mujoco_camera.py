"""G1's MuJoCo ball run with camera perception at placement 3 (docs/robots.md, "G1's camera
runs"): it fell at 8.43 s while the momentum was a level of its own above the posture (the
upper body's posture error up to 1.7 rad, the stance sole on an edge in 30 % of the walk's
periods); with the momentum as weighted rows of the posture level it succeeds."""

from __future__ import annotations

import numpy as np
import pytest

from locoman.robots import Robot
from locoman.scenarios import run_scenario

PLACEMENT = 3  # the ball at (1.67, -0.21) m: 9 steps of up to 0.175 m
INSIDE = 0.95  # share of the walk's periods with the measured ZMP inside the sole contacts


@pytest.mark.slow
def test_g1_camera_run_keeps_its_soles_flat_and_reaches():
    result = run_scenario(
        "ball", sim="mujoco", perception="camera", robot=Robot.load("g1"), placement=PLACEMENT
    )
    assert result.success, result.reason
    assert result.task_error < 0.01
    assert result.hand_activation is not None
    trace = result.trace
    walk = trace.t < result.hand_activation.time
    inside = np.nan_to_num(trace.zmp_margin[walk], nan=-1.0) >= 0.0
    assert inside.mean() >= INSIDE
