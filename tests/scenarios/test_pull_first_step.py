"""Class 80 (docs/reliability.md): the pull's first step is the holding hand's foot. From the
grasp stances of three kinematic door runs (the right foot 0.31 m ahead, the left 0.29 and
0.23 m ahead), a first single support on the hand's foot carried the pelvis toward the held
palm, folded the waist onto its limits, and the ZMP left the sole (14.86 to 14.99 s)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from locoman.geometry import Footstep, rot2, stance_midpoint
from locoman.robots import StepLimits
from locoman.scenarios import ReplanSettings, RunSettings, run_scenario
from locoman.scenarios.door import SUCCESS_ANGLE
from locoman.scenarios.phases.pull import MAX_STEP, stance_steps


@pytest.mark.parametrize("draw", range(20))
def test_the_pull_steps_start_with_the_foot_asked_for(draw):
    """Random stances (either foot up to 0.35 m ahead, any heading) and pull goals behind
    them to either side: the first step is the ``first`` foot's, inside the step limits."""
    rng = np.random.default_rng(draw)
    yaw, lead = rng.uniform(-np.pi, np.pi), rng.uniform(-0.35, 0.35)
    left = Footstep("left", *(rot2(yaw) @ [-lead / 2, 0.11]), yaw)
    right = Footstep("right", *(rot2(yaw) @ [lead / 2, -0.11]), yaw)
    feet = {"left": left, "right": right}
    *midpoint, _ = stance_midpoint(left.pose, right.pose)
    goal = np.array(midpoint) + rot2(yaw) @ [-rng.uniform(0.03, 0.2), rng.uniform(-0.1, 0.1)]
    for side in ("left", "right"):
        assert stance_steps(feet, goal, MAX_STEP, StepLimits(), first=side)[0].side == side


RUNS = {  # kinematic door sweeps seed 124 (run 9) and 126 (runs 3, 8); main fell in run 9
    "seed-124-run-9": (
        dict(placement=1602343736, seed=885468415, drift=0.0481, start_yaw=-0.6152),
        6.6388,
        (111.0, 14.1, 55.5, 99.4, 59.6, 0.0),
    ),
    "seed-126-run-3": (
        dict(placement=510366293, seed=28902794, drift=0.0036, start_yaw=-0.7474),
        2.601,
        (23.6, 30.9, 27.8, 5.5, 19.1, 0.0),
    ),
    "seed-126-run-8": (
        dict(placement=1115009312, seed=743808693, drift=0.0154, start_yaw=-0.794),
        2.3253,
        (26.3, 7.0, 31.3, 28.0, 209.5, 0.0),
    ),
}


@pytest.mark.slow
@pytest.mark.parametrize("name", RUNS)
def test_the_kinematic_pull_from_a_staggered_stance_opens_the_door(name):
    """The run replayed with its recorded replan compute times: run 9 fell at 14.99 s before;
    runs 3 and 8 fell with the front foot first (a rule tried and reverted)."""
    options, slowdown, times = RUNS[name]
    settings = replace(
        RunSettings(), replanning=ReplanSettings(slowdown=slowdown, compute_ms=times)
    )
    result = run_scenario("door", sim="kinematic", settings=settings, **options)
    assert not result.fell, result.reason
    assert result.success, result.reason
    assert result.measured["door_angle_deg"] >= SUCCESS_ANGLE
