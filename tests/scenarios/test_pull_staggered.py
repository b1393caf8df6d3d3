"""Class 79 (docs/reliability.md): the pull from a staggered grasp stance. The kinematic door
sweep of session 12 (seed 124, run 9) ended its walk with the right foot 0.31 m ahead of the
left, under the handle; the pull's first step was the rear foot's, the CoM went over the front
foot, the body onto the held palm, the waist's yaw and pitch and the left shoulder onto their
limits, and at the first single support the ZMP left the sole (14.99 s). The pull's steps now
let the foot that leads in the walk's direction support first (`first_step`): walking
backwards, the rear foot, and the front foot steps back first."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from locoman.geometry import Footstep, rot2, stance_midpoint
from locoman.planning.planner import STAGGER
from locoman.robots import StepLimits
from locoman.scenarios import ReplanSettings, RunSettings, run_scenario
from locoman.scenarios.door import SUCCESS_ANGLE
from locoman.scenarios.phases.pull import MAX_STEP, first_step, stance_steps

LIMITS = StepLimits()
RUN_9 = dict(
    placement=1602343736, seed=885468415, drift=0.0481, start_yaw=-0.6152
)  # `locoman sweep door --runs 200 --sim kinematic --seed 124`, index 9
RUN_9_MS = (111.0, 14.1, 55.5, 99.4, 59.6, 0.0)
"""The replans' compute times [ms] after the initial plan, recorded by the sweep."""
RUN_9_FEET = {  # the executed footprints at its grasp
    "left": Footstep("left", 1.0016, 0.1594, 0.3537),
    "right": Footstep("right", 1.3561, 0.0499, 0.2317),
}


def _stance(rng: np.random.Generator, lead: float) -> dict[str, Footstep]:
    """Two feet about 0.2 m apart across a random heading, the right one ``lead`` [m] ahead."""
    x, y, yaw = rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-math.pi, math.pi)
    spacing = rng.uniform(0.18, 0.26)
    right = np.array([x, y]) + rot2(yaw) @ [lead / 2.0, -spacing / 2.0]
    left = np.array([x, y]) + rot2(yaw) @ [-lead / 2.0, spacing / 2.0]
    turn = rng.uniform(-0.05, 0.05, size=2)  # the lead along the mean heading: within 7 mm
    return {
        "left": Footstep("left", *left, yaw + turn[0]),
        "right": Footstep("right", *right, yaw + turn[1]),
    }


def test_the_pull_from_the_run_9_stance_steps_back_with_the_front_foot_first():
    handle_back = np.array([-0.09, 0.02])  # the first segment's stance, 9 cm back (run 9)
    midpoint = (RUN_9_FEET["left"].position + RUN_9_FEET["right"].position) / 2.0
    steps = stance_steps(RUN_9_FEET, midpoint + handle_back, MAX_STEP, LIMITS)
    assert steps[0].side == "right"  # the front foot (the rear one before: a fall)


@pytest.mark.parametrize("draw", range(40))
def test_a_pull_from_a_staggered_stance_is_supported_by_the_rear_foot_first(draw):
    """Random stances staggered beyond `STAGGER` of the longest step, either foot ahead, and
    a pull's goal behind them (and to either side): the front foot steps first; walking
    forward instead, the rear one. Stances nearly side by side keep the walk's own order."""
    rng = np.random.default_rng(draw)
    stagger = STAGGER * LIMITS.dx[1]
    lead = rng.choice([-1.0, 1.0]) * rng.uniform(stagger + 0.03, 0.36)
    feet = _stance(rng, lead)
    *midpoint, yaw = stance_midpoint(feet["left"].pose, feet["right"].pose)
    back, across = rng.uniform(0.03, 0.2), rng.uniform(-0.1, 0.1)
    front = "right" if lead > 0 else "left"
    behind = midpoint + rot2(yaw) @ [-back, across]
    assert stance_steps(feet, behind, MAX_STEP, LIMITS)[0].side == front
    ahead = midpoint + rot2(yaw) @ [back, across]
    assert stance_steps(feet, ahead, MAX_STEP, LIMITS)[0].side != front
    assert first_step(rng.uniform(-stagger, stagger), -back, stagger) is None


@pytest.mark.slow
def test_the_kinematic_pull_from_run_9s_staggered_stance_opens_the_door():
    """Run 9 replayed with its recorded replan compute times: it fell at 14.99 s before."""
    replanning = ReplanSettings(slowdown=6.6388, compute_ms=RUN_9_MS)
    settings = replace(RunSettings(), replanning=replanning)
    result = run_scenario("door", sim="kinematic", settings=settings, **RUN_9)
    assert not result.fell, result.reason
    assert result.success, result.reason
    assert result.measured["door_angle_deg"] >= SUCCESS_ANGLE
