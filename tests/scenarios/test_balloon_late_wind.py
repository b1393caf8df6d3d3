"""A late wind change in the balloon's envelope (docs/reliability.md class 22): the landing point
moves on after the walk's end, before the hands have entered; the hands must still enter and
follow it within ``reach_bound`` (the kinematic simulation)."""

from __future__ import annotations

import pytest

from locoman.robots import Robot
from locoman.scenarios import run_scenario
from locoman.scenarios.balloon import MAX_SCENARIO_WIND, WIND_LATEST
from locoman.scenarios.result import RunResult

LATE_CHANGES = {  # sweep seed 21 (session 7): missed 9 to 13 cm, the hands never entered
    "change at 3.88 s": dict(
        placement=1343872981,
        seed=1593955649,
        drift=0.0037,
        planner_slowdown=4.4188,
        wind=[(2.1274, -0.014, 0.0437), (3.8751, -0.0049, -0.0043)],
    ),
    "change at 3.76 s": dict(
        placement=850713486,
        seed=1620728392,
        drift=0.0173,
        planner_slowdown=9.4133,
        wind=[(0.1588, 0.0061, 0.0484), (3.7581, 0.0287, -0.03)],
    ),
    "four changes, the last at 3.82 s": dict(
        placement=1645606041,
        seed=435240060,
        drift=0.05,
        planner_slowdown=5.1753,
        wind=[
            (0.2615, 0.0526, 0.0015),
            (0.7879, 0.048, 0.0359),
            (3.1927, 0.0567, -0.0376),
            (3.8162, -0.0091, 0.0234),
        ],
    ),
}


@pytest.fixture(scope="module")
def robot() -> Robot:
    return Robot()


@pytest.mark.parametrize(
    "case",
    [
        "change at 3.88 s",
        pytest.param("change at 3.76 s", marks=pytest.mark.slow),
        pytest.param("four changes, the last at 3.82 s", marks=pytest.mark.slow),
    ],
)
def test_hands_enter_and_follow_a_landing_point_that_moved_on_in_the_reach(robot, case):
    # Before: the goal moved beyond `reach_follow` during the CoM transfer, which switched the
    # momentum balance on; it mirrored the transfer in the torso (WAIST_R 0.19 rad off the final
    # posture), the posture error stayed at 0.21 rad (threshold 0.05), the hands never entered
    # and the palms stayed where the posture held them, 9 to 13 cm from the landing point.
    result = run_scenario("balloon", robot=robot, sim="kinematic", **LATE_CHANGES[case])
    assert result.hand_activation is not None, result.reason
    assert result.success, result.reason
    assert result.task_error <= 0.05


@pytest.mark.slow
@pytest.mark.parametrize("before", [0.0, 0.5])
def test_the_strongest_wind_reversed_late_in_the_envelope_is_caught_after_a_short_walk(
    robot, before
):
    # The derivation's case (`catchable.latest_change`): the envelope's strongest wind reversed
    # ``before`` seconds before `WIND_LATEST`, the balloon let go 1 m ahead (a walk of 4 steps,
    # ended by 5.5 s). In session 7's envelope (4.1 s) a reversal at 3.6 s was in it: the
    # landing point moved ~15 cm after the walk's last plan, the hands followed 10 cm
    # (`reach_bound`), a miss.
    result = reversal(robot, WIND_LATEST - before)
    assert result.success, result.reason


def reversal(robot: Robot, change: float) -> RunResult:
    """The derivation's case: the balloon let go 1 m ahead, the envelope's strongest wind (to
    the left) reversed at ``change`` [s] (kinematic)."""
    return run_scenario(
        "balloon",
        robot=robot,
        sim="kinematic",
        target=(1.0, 0.0, 2.5),
        wind=[(0.0, 0.0, MAX_SCENARIO_WIND), (change, 0.0, -MAX_SCENARIO_WIND)],
    )


@pytest.mark.parametrize(
    "change",
    [3.6, pytest.param(3.9, marks=pytest.mark.slow), pytest.param(4.3, marks=pytest.mark.slow)],
)
def test_a_reversal_seen_after_the_walks_end_is_followed_from_the_stance(robot, change):
    # Classes 37 to 39: the landing point seen moving on after the walk (4 steps) ended at
    # 5.5 s. Before: 3.6 s missed by 6.0 cm (the hands follow 10 cm), 3.9 s by 36.8 cm (a plan
    # of 12 steps from the stance, class 37); 4.3 s was not run before.
    result = reversal(robot, change)
    assert result.success, result.reason
    moved = [r for r in result.replans if r.reason == "goal moved in the reach"]
    assert moved and all(r.accepted and r.steps == 0 for r in moved)
    assert len(result.footsteps_executed) == 2 + 4  # no step after the walk's end
