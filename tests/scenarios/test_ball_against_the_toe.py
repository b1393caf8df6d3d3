"""Class 81 (docs/reliability.md): a ball rolled against the robot's toe, cut by the foot's
pixels in the images, was never measured again (the tracker's blob bordered the robot's own
pixels: occluded), and the hand settled 7.6 cm from it, where it had been estimated rolling
(the MuJoCo ball sweep seed 125 run 35, replayed with its recorded replan compute times)."""

from __future__ import annotations

import pytest
from sweep_replay import replay_sweep_run

RUN_35 = dict(
    seed=64578415,
    drift=0.0014,
    move=(0.1172, -0.8218),
    move_at=4.8873,
    move_speed=0.6987,
    start_yaw=1.6423,
    target=(-0.5497, 1.6126, 0.1),
    light=(0.8016, 15.3403, 20.8721),
)
SLOWDOWN = 7.8273
TIMES = (66.29, 4.87, 16.26, 11.13, 4.32)  # [ms] the sweep's replans after the initial plan


@pytest.mark.slow
def test_a_ball_rolled_against_the_walking_robots_toe_is_reached_where_it_stopped():
    """The ball stops against the right foot's toe at 5.1 s, 1.9 to 4.4 px of its 22 px disc
    cut in the images; measured by its free limb it is reached there (7.6 cm off before)."""
    result = replay_sweep_run(
        "ball", "mujoco", "camera", TIMES, planner_slowdown=SLOWDOWN, **RUN_35
    )
    assert not result.fell, result.reason
    assert result.success, result.reason
