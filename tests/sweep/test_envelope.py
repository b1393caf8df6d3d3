"""The sweep's draws: reproducible, extendable, inside what `run_scenario` accepts, and
spread over the whole envelope (every direction of roll and wind, still air, no roll)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from locoman.errors import UnknownChoice
from locoman.scenarios import ObjectMove, StepDrift, make_scenario
from locoman.scenarios.ball import DISTANCE
from locoman.scenarios.balloon import MAX_SCENARIO_WIND
from locoman.scenarios.disturbances import MAX_DRIFT, MAX_MOVE
from locoman.scenarios.runner import check_start_yaw
from locoman.sweep.envelope import MOVE_LATEST, START_YAWS, WIND_LATEST, draw


def test_the_draws_are_reproducible_and_a_longer_sweep_extends_a_shorter_one():
    first = [draw("ball", 7, i) for i in range(5)]
    assert first == [draw("ball", 7, i) for i in range(5)]
    assert first[:3] == [draw("ball", 7, i) for i in range(3)]
    assert first != [draw("ball", 8, i) for i in range(5)]
    with pytest.raises(UnknownChoice, match="scenario"):
        draw("kite", 0, 0)


def test_ball_rolls_go_every_way_up_to_the_maximum_at_any_time():
    configs = [draw("ball", 0, i) for i in range(400)]
    moves = [c for c in configs if "move" in c]
    assert 0.65 < len(moves) / len(configs) < 0.85  # three in four roll
    lengths = np.array([math.hypot(*c["move"]) for c in moves])
    headings = np.array([math.atan2(c["move"][1], c["move"][0]) for c in moves])
    starts = np.array([c["move_at"] for c in moves])
    assert lengths.max() <= MAX_MOVE and lengths.max() > 0.95 * MAX_MOVE
    assert np.histogram(headings, bins=8, range=(-math.pi, math.pi))[0].min() > 10
    assert starts.min() >= 0 and starts.max() <= MOVE_LATEST and starts.max() > 13
    for c in configs[:50]:  # everything drawn is accepted where a run takes it
        if "move" in c:
            ObjectMove(c["move"][0], c["move"][1], c["move_at"])
        StepDrift(c["drift"])
        assert 0.0 <= c["drift"] <= MAX_DRIFT
        make_scenario("ball", target=c["target"])


def test_ball_targets_and_start_yaws_go_all_around_the_robot():
    configs = [draw("ball", 0, i) for i in range(400)]
    targets = np.array([c["target"] for c in configs])
    distances = np.hypot(targets[:, 0], targets[:, 1])
    bearings = np.arctan2(targets[:, 1], targets[:, 0])
    yaws = np.array([c["start_yaw"] for c in configs])
    assert DISTANCE[0] <= distances.min() < DISTANCE[0] + 0.05
    assert DISTANCE[1] - 0.05 < distances.max() <= DISTANCE[1]
    relative = np.angle(np.exp(1j * (bearings - yaws)))  # the target's bearing from the robot
    for angles in (bearings, yaws, relative):
        assert np.histogram(angles, bins=8, range=(-math.pi, math.pi))[0].min() > 25
    assert np.all(np.abs(yaws) <= START_YAWS["ball"])
    assert np.mean(np.abs(relative) > 1.6) > 0.4  # out of the cameras' view at the start
    for c in configs[:50]:
        make_scenario("ball", target=c["target"])
        check_start_yaw(c["start_yaw"])


def test_the_other_scenarios_draw_their_start_yaw_within_their_range():
    yaws = [draw("wall", 0, i)["start_yaw"] for i in range(100)]
    assert max(map(abs, yaws)) <= START_YAWS["wall"] and max(map(abs, yaws)) > 0.45
    assert "start_yaw" not in draw("balloon", 0, 0) and "start_yaw" not in draw("door", 0, 0)


def test_balloon_winds_are_still_single_gusts_or_several_changes():
    winds = [draw("balloon", 0, i)["wind"] for i in range(300)]
    still = [w for w in winds if w == [[0.0, 0.0, 0.0]]]
    gusts = [w for w in winds if len(w) == 2 and w[-1][1:] == [0.0, 0.0]]
    assert len(still) > 60 and len(gusts) > 60 and any(len(w) >= 3 for w in winds)
    speeds = [math.hypot(vx, vy) for w in winds for _, vx, vy in w]
    assert max(speeds) <= MAX_SCENARIO_WIND and max(speeds) > 0.9 * MAX_SCENARIO_WIND
    assert max(t for w in winds for t, _, _ in w[:1]) <= WIND_LATEST
    for w in winds[:50]:
        make_scenario("balloon", wind=w)  # times increase, speeds within the limit
