"""A ball that rolls about the reach's start or as it ends (docs/reliability.md classes 91, 92).

The default kinematic ball run (ideal perception): the hand enters at 10.1 s, and on main
8b6bdd1 the reach ended settled at 11.11 s. Rolls are drawn at random (direction uniform;
length, speed and start uniform within the ball's envelope, docs/scenarios/ball.md):

- once the hand is in, short enough for the hand to follow (within ``reach_follow``): its
  target stepped at a perception update, and the arm's momentum put the ZMP out within the
  tick (class 92; sweep seed 142 runs 171, 182; on main, 1 of these 6 draws fell);
- just before the reach's end, fast and long: the first update beyond the follow came as the
  hand settled on its old target, and the reach ended there (class 91, run 137; on main both
  draws ended 10 cm off).

Each run must succeed with the ZMP inside the support polygon at every tick from the roll
on. Run 194 of the sweep is replayed (a roll beyond the follow just after the hand followed
its first update: the stand-up took the still-moving hand out of the stack at once and the
ZMP went out at that tick; on main it fell at 10.51 s).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from sweep_replay import replay_sweep_run

from locoman.scenarios import RunResult, run_scenario

RUN_194 = dict(  # the kinematic ideal ball sweep seed 142's run 194
    seed=2068119555,
    drift=0.0443,
    move=(-0.571, 0.4892),
    move_at=10.2511,
    move_speed=0.7613,
    planner_slowdown=2.1273,
    start_yaw=-0.2878,
    target=(1.8102, -0.402, 0.1),
)
TIMES_194 = (356.011, 4.687, 4.759, 6.973, 4.207, 3.744, 3.423)  # [ms] its replans


def _draws(
    seed: int, count: int, length, speed, start
) -> list[tuple[tuple[float, float], float, float]]:
    """``count`` rolls ((dx, dy) [m], start [s], speed [m/s]), their direction uniform and
    length, speed and start uniform in the (lo, hi) ranges given."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(count):
        angle, norm = rng.uniform(0.0, 2.0 * math.pi), rng.uniform(*length)
        move = (round(norm * math.cos(angle), 4), round(norm * math.sin(angle), 4))
        out.append(
            (move, round(float(rng.uniform(*start)), 4), round(float(rng.uniform(*speed)), 4))
        )
    return out


FOLLOWED = _draws(92, 6, length=(0.04, 0.05), speed=(0.5, 1.0), start=(10.1, 10.8))
AS_IT_ENDS = _draws(91, 2, length=(0.3, 0.6), speed=(0.75, 1.0), start=(11.0, 11.03))


@pytest.mark.slow
@pytest.mark.parametrize(("move", "move_at", "move_speed"), FOLLOWED + AS_IT_ENDS)
def test_a_roll_about_the_reach_keeps_the_zmp_inside_and_ends_on_the_ball(
    move, move_at, move_speed
):
    result = run_scenario(
        "ball", sim="kinematic", move=move, move_at=move_at, move_speed=move_speed
    )
    _assert_inside_and_on_the_ball(result, move_at)


@pytest.mark.slow
def test_sweep_run_194_stands_up_from_a_moving_hand_without_falling():
    result = replay_sweep_run("ball", "kinematic", "ideal", TIMES_194, **RUN_194)
    _assert_inside_and_on_the_ball(result, RUN_194["move_at"])


def _assert_inside_and_on_the_ball(result: RunResult, since: float) -> None:
    """``result`` a success, its ZMP inside the support polygon at every tick from ``since``
    [s]."""
    assert result.success, result.reason
    t = np.asarray(result.trace.t)
    margin = [math.inf if m is None else m for m in result.trace.zmp_margin]
    assert float(np.min(np.asarray(margin)[t >= since])) >= 0.0
