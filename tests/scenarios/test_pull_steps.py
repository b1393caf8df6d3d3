"""The pull's steps (`stance_steps`): inside the step limits from the foot each is taken from,
whatever stance a drifted walk left, and to the stance asked for."""

import numpy as np
import pytest

from locoman.geometry import Footstep, relative, stance_midpoint
from locoman.robots import StepLimits
from locoman.scenarios.phases.pull import MAX_STEP, stance_steps
from locoman.tasks.limits import side_step_limits

LIMITS = StepLimits()


def _steps_off_limits(feet: dict[str, Footstep], steps: tuple[Footstep, ...]) -> list:
    latest = dict(feet)
    off = []
    for step in steps:
        stance = latest["right" if step.side == "left" else "left"]
        d = relative(stance.pose, step.pose)
        box = side_step_limits(LIMITS, step.side)
        if np.any(d < box[:, 0] - 1e-9) or np.any(d > box[:, 1] + 1e-9):
            off.append(d.round(4).tolist())
        latest[step.side] = step
    return off


@pytest.mark.parametrize(
    "left, right",
    [
        ((1.0, 0.0825, 0.0), (1.0, -0.0825, 0.0)),  # 16.5 cm apart: under the 17 cm
        ((1.02, 0.085, 0.04), (0.99, -0.084, -0.03)),  # a sweep's stance: drift 0.04
        ((1.0, 0.17, -0.05), (1.03, -0.17, 0.05)),  # 34 cm apart, toes in
    ],
)
@pytest.mark.parametrize("goal", [(0.7, 0.1), (0.85, -0.05), (1.0, 0.0)])
def test_pull_steps_from_a_drifted_stance_are_inside_the_limits(left, right, goal):
    feet = {"left": Footstep("left", *left), "right": Footstep("right", *right)}
    steps = stance_steps(feet, np.array(goal), MAX_STEP, LIMITS)
    assert _steps_off_limits(feet, steps) == []
    last = {s.side: s for s in steps}
    end = {**feet, **last}
    x, y, yaw = stance_midpoint(end["left"].pose, end["right"].pose)
    start_yaw = stance_midpoint(feet["left"].pose, feet["right"].pose)[2]
    assert np.hypot(x - goal[0], y - goal[1]) < 0.005  # the stance asked for
    assert yaw == pytest.approx(start_yaw, abs=1e-9)  # at the same heading
    along = np.array([[s.x, s.y] for s in steps])
    if len(along) > 2:  # no step longer than the pull's
        assert (
            np.max(np.linalg.norm(np.diff(along[::2], axis=0), axis=1))
            <= np.hypot(*MAX_STEP) * 2 + 1e-9
        )


@pytest.mark.parametrize("goal", [(0.7, 0.1), (0.85, -0.05)])
def test_the_pull_steps_keep_the_runs_step_margin_inside_the_limits(goal):
    """`PullPhase` clips its steps into the limits shrunk by the run's step margin, as the walk
    does: clipped onto the edge itself, a step left the limits by the soles' tracking error
    (3 of 30 runs of `locoman sweep door --runs 30 --seed 83`, session 8)."""
    from locoman.scenarios.settings import PlannerSettings

    distance, angle = PlannerSettings.step_margin
    feet = {
        "left": Footstep("left", 1.0, 0.17, -0.05),
        "right": Footstep("right", 1.03, -0.17, 0.05),
    }
    steps = stance_steps(feet, np.array(goal), MAX_STEP, LIMITS.shrunk(distance, angle))
    latest, clipped = dict(feet), 0
    for step in steps:
        d = relative(latest["right" if step.side == "left" else "left"].pose, step.pose)
        box = side_step_limits(LIMITS, step.side)
        inside = np.minimum(d - box[:, 0], box[:, 1] - d)
        assert np.all(inside[:2] >= distance - 1e-9) and inside[2] >= angle - 1e-9, d
        clipped += bool(np.any(np.isclose(inside[:2], distance)))
        latest[step.side] = step
    assert clipped  # a step at the shrunk edge: the margin is what keeps it inside
