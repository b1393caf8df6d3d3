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
