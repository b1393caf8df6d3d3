"""The wall scenario end to end (kinematic, noisy perception, frozen replanning): the ball is
hidden behind the wall at the start, the robot heads for the assumed position, replans when it
first sees the ball, walks around the wall and reaches it."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest

from locoman.planning import FootstepPlanner
from locoman.robots import Robot
from locoman.scenarios import RunResult, make_simulator, run
from locoman.scenarios.wall import BODY_CLEARANCE, REACH_POSTURE_SPEED, WallScenario
from locoman.tasks.obstacle_clearance import STANCE_CLEARANCE


class _Watched(WallScenario):
    """The default wall scene, recording what each visibility check answered."""

    def __init__(self) -> None:
        super().__init__()
        self.answers: list[bool] = []

    def visible(self, eye: np.ndarray, point: np.ndarray) -> bool:
        self.answers.append(super().visible(eye, point))
        return self.answers[-1]


@dataclass(frozen=True)
class WallRun:
    scenario: _Watched
    result: RunResult


@pytest.fixture(scope="module")
def wall_run() -> WallRun:
    scenario = _Watched()
    sim = make_simulator("kinematic", Robot(), scenario)
    result = run(scenario, sim, sim_name="kinematic", perception="noisy", replan="frozen")
    return WallRun(scenario, result)


def test_the_hidden_ball_is_reached_around_the_wall(wall_run: WallRun) -> None:
    result = wall_run.result
    assert result.success, result.reason
    assert not result.fell
    assert result.task_error < wall_run.scenario.tolerance
    # around an end of the wall: some footprint lies beyond it in y
    wall = wall_run.scenario.wall
    ys = [abs(f.y - wall.position[1]) for f in result.footsteps_executed]
    assert max(ys) > wall.length / 2


def test_the_reach_closes_its_posture_at_the_wall_s_speed(wall_run: WallRun) -> None:
    # class 83: on main this reach, 1.46 rad off its posture, closed at 2.37 rad/s
    trace = wall_run.result.trace
    error, t = np.asarray(trace.posture_error), np.asarray(trace.t)
    start = int(np.argmax(np.diff(error))) + 1  # the reach's posture: its error jumps
    assert error[start] > 1.0
    closing = -np.diff(error[start:]) / np.diff(t[start:])
    assert closing.max() <= REACH_POSTURE_SPEED * 1.01


def test_every_footprint_keeps_off_the_grown_wall(wall_run: WallRun) -> None:
    robot = Robot()
    margin = FootstepPlanner(robot).obstacle_margin
    (grown,) = wall_run.scenario.obstacles()
    gaps = [
        grown.clearance(np.array([f.x, f.y, f.yaw]), robot.description.sole)[0]
        for f in wall_run.result.footsteps_executed
    ]
    assert min(gaps) > margin - 1e-3


def test_the_pelvis_path_keeps_off_the_wall(wall_run: WallRun) -> None:
    """The midpoint of every executed stance after the start (where the pelvis passes) keeps
    the stance clearance of a tall obstacle from the wall's base, beyond the grown wall."""
    margin = FootstepPlanner(Robot()).obstacle_margin
    (base,) = wall_run.scenario.obstacles(grow=0.0)
    p = np.array([[f.x, f.y] for f in wall_run.result.footsteps_executed])
    d = base.signed_distance((p[1:-1] + p[2:]) / 2)
    assert d.min() > BODY_CLEARANCE + STANCE_CLEARANCE + margin - 1e-3


def test_the_first_sighting_asks_for_a_replan(wall_run: WallRun) -> None:
    """One visibility check per perception update: hidden at the start, in sight later; the
    replan for the target is asked at the first update that sees the ball."""
    answers, updates = wall_run.scenario.answers, wall_run.result.perception_updates
    assert len(answers) == len(updates)
    assert not answers[0]
    first = answers.index(True)
    asked = [r.t for r in wall_run.result.replans if "target moved" in r.reason]
    assert asked and asked[0] == pytest.approx(updates[first].estimate.t)


def test_a_hidden_target_without_an_assumed_position_fails_at_the_start() -> None:
    class Unknown(WallScenario):
        def assumed_position(self) -> None:  # type: ignore[override]
            return None

    scenario = Unknown()
    result = run(
        scenario,
        make_simulator("kinematic", Robot(), scenario),
        sim_name="kinematic",
        perception="noisy",
    )
    assert not result.success
    assert result.reason.startswith("noisy perception did not find the target: ")


def test_the_run_plot_draws_the_grown_wall(wall_run: WallRun, tmp_path) -> None:
    from matplotlib.figure import Figure
    from matplotlib.patches import Polygon

    from locoman.tasks import PolygonObstacle
    from locoman.viz.run_plot import _obstacles, plot_run

    (grown,) = wall_run.scenario.obstacles()
    assert isinstance(grown, PolygonObstacle)
    axes = Figure().add_subplot()
    _obstacles(axes, [grown])
    (patch,) = axes.patches
    assert isinstance(patch, Polygon)
    np.testing.assert_allclose(patch.get_xy()[:4], grown.vertices)  # closed: first repeated
    plot_run(wall_run.result, tmp_path / "wall.png")  # by default the wall scenario's obstacles
    assert (tmp_path / "wall.png").stat().st_size > 0
