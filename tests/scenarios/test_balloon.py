"""The balloon scenario: a catch with both hands judged from the simulated world, a miss, its
options and their validation (the kinematic simulation; MuJoCo in test_balloon_mujoco.py)."""

from __future__ import annotations

import numpy as np
import pytest

from locoman import cli
from locoman.errors import InvalidInput
from locoman.robots import SIDES, Robot
from locoman.scenarios import BalloonScenario, make_scenario, make_simulator, run
from locoman.scenarios.balloon import RANDOM


@pytest.fixture(scope="module")
def robot() -> Robot:
    return Robot()


def _run(robot: Robot, scenario: BalloonScenario, **options):
    simulator = make_simulator("kinematic", robot, scenario)
    return run(scenario, simulator, sim_name="kinematic", **options), simulator


def _palms(robot: Robot, simulator) -> list[np.ndarray]:
    q = simulator.q_measured()
    return [robot.frame_placement(robot.palm_frame(side), q).translation for side in SIDES]


def test_the_drifting_balloon_is_caught_between_both_palms_in_the_world(robot):
    result, simulator = _run(robot, BalloonScenario(), perception="ideal")
    assert result.success, result.reason
    balloon = simulator.object_state("balloon").position
    left, right = _palms(robot, simulator)
    middle = 0.5 * (left + right)
    assert np.linalg.norm(balloon - middle) <= 0.05  # judged here, from the world
    assert abs(balloon[2] - middle[2]) < 0.01  # at the moment it came down to the hands
    assert balloon[1] > 0.3  # the wind drifted it to the left ...
    assert any(r.reason == "target moved" for r in result.replans[1:])  # ... and the plan moved
    assert np.linalg.norm(left - right) == pytest.approx(0.26, abs=0.02)  # the palms hold it
    assert result.task_error == result.measured["catch_error"]
    assert result.measured["catch_time"] == pytest.approx(result.sim_time)
    assert not result.fell and not result.grasped


def test_in_still_air_it_is_caught(robot):
    # The momentum task held at zero above the gaze made the arms mirror the torso leaning back
    # to look up: fell at 3.37 s (docs/reliability.md class 3).
    result, _ = _run(robot, BalloonScenario(wind=[(0.0, 0.0, 0.0)]), perception="ideal")
    assert result.success, result.reason
    assert result.task_error < 0.01


def test_a_gust_and_its_counter_gust_are_caught(robot):
    # fell at 3.4 s like still air (class 3); the balloon drifts 0.45 m right and back ahead
    gust = BalloonScenario(wind=[(0.3, 0.3, -0.3), (2.0, -0.2, 0.2), (3.0, 0.0, 0.0)])
    result, _ = _run(robot, gust, perception="ideal")
    assert result.success, result.reason


def test_a_balloon_that_comes_down_before_the_hands_are_up_is_missed(robot):
    early = BalloonScenario(center=(1.5, 0.0, 1.5), wind=[])  # down at the hands mid-walk
    result, simulator = _run(robot, early, perception="ideal")
    assert not result.success and not result.fell
    assert "from their midpoint" in result.reason, result.reason
    balloon = simulator.object_state("balloon").position
    left, right = _palms(robot, simulator)
    middle = 0.5 * (left + right)
    assert balloon[2] == pytest.approx(middle[2], abs=0.01)  # judged as it came down to them
    assert result.task_error == pytest.approx(np.linalg.norm(balloon - middle))
    assert result.task_error > 0.05 or np.linalg.norm(left - right) > 0.36
    assert result.measured["catch_time"] < 8.0  # before the hands could be up


def test_random_placements_stay_in_their_documented_ranges():
    for seed in range(5):
        scenario = make_scenario("balloon", placement=seed)
        assert isinstance(scenario, BalloonScenario)
        x, y, z = scenario.center
        assert RANDOM["x"][0] <= x <= RANDOM["x"][1] and RANDOM["y"][0] <= y <= RANDOM["y"][1]
        assert z == 2.5
    assert make_scenario("balloon", placement=3).center.tolist() == (
        make_scenario("balloon", placement=3).center.tolist()
    )
    windy = make_scenario("balloon", placement=1, wind=[(0.0, 0.1, 0.0)])
    assert isinstance(windy, BalloonScenario) and windy.wind.changes == ((0.0, 0.1, 0.0),)


@pytest.mark.parametrize(
    ("options", "message"),
    [
        (
            {"center": (1.2, 0.0, 5.0)},
            r"balloon scenario: --target Z \(its start\) must be in \[1.5, 3.5\] m, got 5",
        ),
        ({"catch_height": 2.0}, r"catch height must be in \[0.8, 1.2\] m, got 2"),
        ({"wind": [(1.0, 9.0, 0.0)]}, "wind speed 9 m/s at t = 1 s is above the maximum 5 m/s"),
    ],
)
def test_bad_options_are_refused(options, message):
    with pytest.raises(InvalidInput, match=message):
        BalloonScenario(**options)


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["balloon", "--wind", "-1", "0", "0"], "wind time must be >= 0 s, got -1"),
        (
            ["balloon", "--wind", "2", "0", "0", "--wind", "1", "0", "0"],
            "wind times must increase, got 1 s after 2 s",
        ),
        (["ball", "--wind", "1", "0", "0"], "--wind is not an option of the ball scenario"),
        (
            ["balloon", "--target", "1", "0", "9"],
            "balloon scenario: --target Z (its start) must be in [1.5, 3.5] m",
        ),
    ],
)
def test_bad_input_on_the_command_line_exits_2_with_one_line(argv, message, capsys):
    code = cli.main(["run", *argv, "--sim", "kinematic"])
    assert code == 2
    err = capsys.readouterr().err.strip()
    assert message in err and "\n" not in err


def test_hands_that_follow_a_balloon_drifting_after_the_walk_do_not_topple_the_robot(robot):
    # Sweep balloon seed 1 run 23: the balloon drifted on after the walk, the hands entered
    # 0.1 m (`reach_bound`) off the posture's palms with the momentum free, the arms ran at
    # 1.7 rad/s and the robot fell at 9.70 s (ZMP 2.4 cm out). A catch that cannot happen is a
    # miss standing.
    from locoman.scenarios import run_scenario

    result = run_scenario(
        "balloon",
        robot=robot,
        sim="kinematic",
        placement=52851245,
        seed=1633878072,
        drift=0.0366,
        wind=[(0.1115, 0.1671, -0.4557), (3.0117, 0.0, 0.0)],
        planner_slowdown=1.0854,
    )
    assert not result.fell, result.reason
    # judged in the world: since the landing predictor (session 7) a catch, else a miss
    assert result.success or "came down to the hands" in result.reason, result.reason


@pytest.mark.parametrize("predicted", [True, False])
def test_a_steady_wind_at_the_envelope_edge_is_caught_where_the_balloon_comes_down(
    robot, predicted, monkeypatch
):
    # The farthest release of the envelope, 0.07 m/s (`MAX_SCENARIO_WIND`) straight on: the
    # balloon drifts 0.38 m while it falls. Aimed at where it was (session 6's goal, no
    # prediction) the walk ended short and it came down 17.7 cm from the hands' midpoint.
    scenario = BalloonScenario(center=(1.5, 0.3, 2.5), wind=[(0.0, 0.07, 0.0)])
    if not predicted:
        monkeypatch.setattr(BalloonScenario, "predictor", lambda self: None)
    result, simulator = _run(robot, scenario, perception="ideal")
    landed = simulator.object_state("balloon").position
    assert landed[0] - 1.5 > 0.3  # it drifted on
    if predicted:
        assert result.success, result.reason
        assert result.task_error < 0.02
    else:
        assert not result.success and "from their midpoint" in result.reason
