"""Class 89 (docs/reliability.md): a ball that rolls on as the walk ends. Once the walk's last
step had landed, every "target moved" replan could move the final posture alone, warm-started
on the stance: it leaned the body after the ball (0.6 m from the CoM, 3 cm lower) rather than
add a step, and the reach fell in its transfer (the kinematic ball sweep seed 142, run 83). The
walk now leaves a roll after its last landing to its end, which plans from the stance for the
goal (`Approach.replan_at_walk_end`: "goal moved off the plan"), steps included."""

from __future__ import annotations

import math

import numpy as np
import pytest
from sweep_replay import replay_sweep_run

from locoman.scenarios import run_scenario
from locoman.scenarios.phases.approach import MOVED_OFF

LAST_LANDING = 6.1  # [s] the default ball's walk: its last step lands then, it ends at 6.9 s

RUN_83 = dict(
    seed=1215117019,
    drift=0.0283,
    move=(0.2123, 0.7544),
    move_at=6.2471,
    move_speed=0.2169,
    planner_slowdown=1.9912,
    start_yaw=-0.4638,
    target=(2.8944, 0.3291, 0.1),
)
TIMES = (  # [ms] the sweep's replans after the initial plan
    5.673, 6.37, 10.492, 10.381, 37.81, 19.871, 13.375, 9.374, 5.469,
    4.672, 4.967, 7.295, 5.211, 8.007, 11.394, 5.841, 14.146,
)  # fmt: skip


def _rolls(n: int, seed: int) -> list[tuple[tuple[float, float], float, float]]:
    """``n`` rolls (move [m], start [s], speed [m/s]) of the default ball, away from the robot
    or sideways, 0.4 to 0.8 m, begun about the walk's last landing: still rolling at its end."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        angle, length = rng.uniform(-1.6, 1.6), rng.uniform(0.4, 0.8)
        move = (round(length * math.cos(angle), 3), round(length * math.sin(angle), 3))
        out.append((move, round(rng.uniform(5.9, 6.5), 2), round(rng.uniform(0.3, 0.6), 2)))
    return out


@pytest.mark.parametrize(("move", "move_at", "speed"), _rolls(3, seed=89))
def test_a_roll_after_the_walks_last_landing_is_planned_from_the_stance(move, move_at, speed):
    result = run_scenario("ball", sim="kinematic", move=move, move_at=move_at, move_speed=speed)
    assert not result.fell, result.reason
    assert result.success, result.reason
    np.testing.assert_allclose(result.grasp_point, [2.0 + move[0], move[1], 0.2], atol=1e-9)
    late = [r for r in result.replans if r.t > LAST_LANDING + 0.05 and r.reason == "target moved"]
    assert [r for r in late if r.steps == 0] == []  # no posture-only replan for the roll
    assert MOVED_OFF in [r.reason for r in result.replans]


def test_sweep_seed_142_run_83_walks_to_the_ball_that_rolled_off_the_stance():
    """The ball rolled 0.78 m from 6.25 s at 0.22 m/s; the walk's last step landed at 8.5 s
    and three posture-only replans followed it: a fall at 10.84 s, ZMP 3.7 cm out."""
    result = replay_sweep_run("ball", "kinematic", "ideal", TIMES, **RUN_83)
    assert not result.fell, result.reason
    assert result.success, result.reason
    assert MOVED_OFF in [r.reason for r in result.replans]
