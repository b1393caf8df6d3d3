"""Class 82 (docs/reliability.md): the pull's walks keep the upper body's posture as it stands.
With the reach's final posture as the reference, the body holding the handle at the walking
height stood 1.3 rad from it; from a wide staggered grasp stance (the left foot 0.32 m ahead
and 0.34 m to the side) the posture level's demand stayed above the loop-gain bound, whose
scaling jumped the rates in one period and put the ZMP 5.7 cm out of the sole (15.05 s)."""

from __future__ import annotations

from dataclasses import replace

import pytest

from locoman.scenarios import ReplanSettings, RunSettings, run_scenario
from locoman.scenarios.door import SUCCESS_ANGLE

SLOWDOWN = 3.0452
"""The run's planner slowdown; `TIMES` [ms]: its replans' recorded compute times."""
TIMES = (5.5586, 3.7580, 2.5318, 120.1923, 0.0)


@pytest.mark.slow
def test_the_kinematic_pull_from_a_wide_staggered_stance_opens_the_door():
    """The kinematic door sweep seed 131's run 15 (main 396065b fell at 15.05 s), replayed
    with its recorded replan compute times, stays up and opens the door."""
    settings = replace(
        RunSettings(), replanning=ReplanSettings(slowdown=SLOWDOWN, compute_ms=TIMES)
    )
    result = run_scenario(
        "door",
        sim="kinematic",
        settings=settings,
        placement=1222688103,
        seed=1560335134,
        drift=0.0271,
        start_yaw=-0.2628,
    )
    assert not result.fell, result.reason
    assert result.success, result.reason
    assert result.measured["door_angle_deg"] >= SUCCESS_ANGLE
