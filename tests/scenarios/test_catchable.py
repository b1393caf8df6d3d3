"""The balloon's catchable winds: the envelope's constants follow from the robot's walk and the
flight model, every wind the sweep draws is in reach, and a wind that blows the balloon out of
reach is refused."""

from __future__ import annotations

import math

import numpy as np
import pytest

from locoman import cli
from locoman.errors import InvalidInput
from locoman.robots import Robot
from locoman.scenarios import RunSettings
from locoman.scenarios.balloon import (
    BALLOON,
    MAX_SCENARIO_WIND,
    RANDOM,
    WIND_LATEST,
    BalloonScenario,
)
from locoman.scenarios.catchable import (
    Walker,
    fall,
    latest_change,
    max_wind,
    out_of_reach,
    reach_of,
    steps_to,
)
from locoman.sim.balloon_flight import WindSchedule
from locoman.sweep.envelope import draw

FARTHEST = math.hypot(RANDOM["x"][1], RANDOM["y"][1])  # [m] the farthest release of the envelope


@pytest.fixture(scope="module")
def robot() -> Robot:
    return Robot()


@pytest.fixture(scope="module")
def walker(robot) -> Walker:
    return Walker.of(robot, reach_of(robot))


def test_the_walker_is_the_profiles_steps_and_timing(robot, walker):
    limits, walking = robot.description.step_limits, robot.description.walking
    assert walker.speed == pytest.approx(
        (limits.dx[1] - 0.005) / (walking.single_support + walking.double_support)
    )
    assert 0.2 < walker.reach < 0.5  # the palms ahead of the stance
    # no faster than the planner: a 3.5 m catch takes it at least the steps the bound says
    steps = (3.5 - walker.reach + 0.5 * walker.step) / walker.step
    assert steps <= 12  # the planner's 12 steps (docs/scenarios/balloon.md)


def test_the_envelope_is_the_derived_bound(robot, walker):
    bound = max_wind(walker, BALLOON, 1.0, FARTHEST)
    assert MAX_SCENARIO_WIND <= bound < MAX_SCENARIO_WIND + 0.01
    nearest = np.array([RANDOM["x"][0], 0.0, 1.0])  # the shortest walk: 4 steps, ends at 5.5 s
    latest = latest_change(walker, BALLOON, 1.0, MAX_SCENARIO_WIND, steps_to(robot, nearest))
    assert latest == pytest.approx(3.2)  # by the shortest walk's end, exact measurements
    # the camera's view is later and noisier (a reversal at 3.2 s missed in MuJoCo by 6.2 cm,
    # docs/scenarios/balloon.md): the envelope keeps session 8's 3.0 s, never narrower
    assert WIND_LATEST == 3.0


def test_a_walk_ends_after_its_steps_and_the_final_double_support(robot, walker):
    timing = RunSettings().for_robot(robot).control.timing
    start = timing.start_delay + timing.initial_double_support
    period = timing.single_support + timing.double_support
    ends = timing.single_support + timing.final_double_support
    assert walker.walk_end(4) == pytest.approx(start + 3 * period + ends)
    assert walker.walk_end(4) == pytest.approx(5.5)  # JVRC-1: the last step lands at 4.5 s


def test_at_the_bound_the_balloon_comes_down_at_the_edge_of_the_reach(walker):
    speed = max_wind(walker, BALLOON, 1.0, FARTHEST)
    at = (FARTHEST, 0.0, BALLOON.position[2])
    from dataclasses import replace

    far = replace(BALLOON, position=at)
    assert out_of_reach(walker, far, WindSchedule([(0.0, speed * 0.99, 0.0)]), 1.0) is None
    assert out_of_reach(walker, far, WindSchedule([(0.0, speed * 1.05, 0.0)]), 1.0) is not None
    # blowing toward the robot the same wind stays in reach
    assert out_of_reach(walker, far, WindSchedule([(0.0, -speed * 1.05, 0.0)]), 1.0) is None
    time, drift = fall(far, WindSchedule([(0.0, speed, 0.0)]), 1.0)
    assert time == pytest.approx(10.0, abs=0.1) and drift[0] > 0.2


def test_every_wind_the_sweep_draws_is_in_reach(walker):
    for index in range(60):
        config = draw("balloon", 21, index)
        changes = config["wind"]
        assert all(math.hypot(vx, vy) <= MAX_SCENARIO_WIND for _, vx, vy in changes)
        assert all(t <= WIND_LATEST for t, _, _ in changes)
        scene = BalloonScenario.randomized(config["placement"], wind=changes)
        assert out_of_reach(walker, scene.balloon, scene.wind, 1.0) is None


def test_a_wind_that_blows_it_out_of_reach_is_refused(robot):
    BalloonScenario().check_for(robot, None)  # the default wind: a sideways gust, in reach
    with pytest.raises(InvalidInput, match="outside the balloon scenario's envelope"):
        BalloonScenario(wind=[(0.0, 0.5, 0.0)]).check_for(robot, None)


def test_on_the_command_line_it_exits_2_with_one_line(capsys):
    code = cli.main(["run", "balloon", "--sim", "kinematic", "--wind", "0", "1", "0"])
    err = capsys.readouterr().err.strip()
    assert code == 2
    assert len(err.splitlines()) == 1 and "farther than its walk" in err, err
    assert np.isfinite(float(err.split(" m from the robot")[0].split()[-1]))
