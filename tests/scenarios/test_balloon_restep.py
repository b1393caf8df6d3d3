"""The balloon's landing point moving on once the walk has ended (docs/reliability.md classes 37
to 39): the plan from the stance is short (37), a walk from it that cannot be in time is not
walked (38), and before the reach's transfer has arrived its posture is planned again from the
stance (39). The MuJoCo misses here; the kinematic reversals in test_balloon_late_wind.py."""

from __future__ import annotations

from dataclasses import replace

import pytest

from locoman.robots import Robot
from locoman.scenarios import ReplanSettings, RunSettings, run_scenario

MISSES = {  # the MuJoCo sweep seed 81 (session 8, camera): missed by 30 and 39 cm
    "run 6": dict(
        placement=571422058,
        seed=5720788,
        drift=0.0133,
        wind=[
            (0.457, -0.0606, -0.0053),
            (1.0638, -0.0188, -0.0331),
            (1.7316, -0.0245, 0.011),
            (2.641, -0.0519, -0.0049),
        ],
        light=(1.1917, 60.6043, 69.8029),
    ),
    "run 14": dict(
        placement=992038825,
        seed=1174709951,
        drift=0.002,
        wind=[
            (0.7313, 0.0052, 0.0121),
            (1.0168, -0.0037, 0.0094),
            (2.1925, -0.0292, -0.0189),
            (2.3484, -0.0246, -0.0235),
        ],
        light=(0.6399, -147.3626, 35.481),
    ),
}
TIMING = {  # the slowdown and the replans' compute times [ms] the sweep recorded (runs.jsonl)
    "run 6": (9.0961, (70.3, 47.6, 28.1, 56.0, 50.9, 58.3, 59.6, 63.6, 369.2, 72.7, 113.3)),
    "run 14": (6.0176, (80.8, 29.1, 64.0, 67.8, 270.1, 67.3, 625.3, 48.3, 17.0, 48.2)),
}


@pytest.fixture(scope="module")
def robot() -> Robot:
    return Robot()


@pytest.mark.slow
@pytest.mark.parametrize("case", ["run 6", "run 14"])
def test_the_mujoco_misses_of_a_late_settling_prediction_are_caught(robot, case):
    # The camera's prediction settled on the landing point after the walk had ended; the plan
    # from the stance at 6.4 s took 8 and 10 steps (class 37: turned round to the target's far
    # side), the balloon came down while the robot still walked. Replayed with the sweep's
    # timing (`ReplanSettings.compute_ms`).
    slowdown, times = TIMING[case]
    settings = replace(
        RunSettings(), replanning=ReplanSettings(slowdown=slowdown, compute_ms=times)
    )
    result = run_scenario(
        "balloon",
        robot=robot,
        sim="mujoco",
        perception="camera",
        settings=settings,
        **MISSES[case],
    )
    assert result.success, result.reason
