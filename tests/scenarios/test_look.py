"""The look at the start of a run: a target in view is found at once, one that the first update
misses a few updates later, one behind the robot by the gaze search and the turn, and one that
is nowhere reported "not found" after the whole documented search, standing."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest

from locoman.control.controller import WholeBodyController
from locoman.errors import InvalidInput
from locoman.geometry import stance_midpoint
from locoman.robots import SIDES, Robot
from locoman.scenarios import BallScenario, RunSettings, make_simulator, run, run_scenario
from locoman.scenarios.loop import ControlLoop
from locoman.scenarios.perceive import Perception
from locoman.scenarios.phases.look import LookPhase
from locoman.scenarios.recorder import Recorder
from locoman.scenarios.search_pattern import SearchPattern
from locoman.scenarios.sensing import Sensing
from locoman.scenarios.start import ready
from locoman.sim.kinematic import KinematicSim
from locoman.sweep.footsteps import check_footsteps
from locoman.walking import PatternGenerator


class Hidden(BallScenario):
    """A ball the scene always hides from the cameras: the target that is nowhere."""

    def visible(self, eye, point):
        del eye, point
        return False


@pytest.fixture(scope="module")
def robot() -> Robot:
    return Robot()


class GazeYaw:
    """Records the cameras' optical axis heading [rad] and the joint angles every period."""

    def __init__(self, robot: Robot):
        self.robot, self.data = robot, robot.model.createData()
        self.frame = robot.frame_id("gaze")
        self.yaws: list[float] = []
        self.down: list[float] = []  # the optical axis' downward component
        self.q: list[np.ndarray] = []

    def on_tick(self, tick) -> None:
        q = tick.simulator.q_measured()
        pin.framesForwardKinematics(self.robot.model, self.data, q)
        z = self.data.oMf[self.frame].rotation[:, 2]
        self.yaws.append(math.atan2(z[1], z[0]))
        self.down.append(-z[2])
        self.q.append(q)


def test_the_gaze_search_turns_the_gaze_to_each_bearing_within_the_joint_limits(robot):
    scenario = Hidden()
    sim = KinematicSim(robot, scenario.objects())
    control = RunSettings().for_robot(robot).control
    sim.reset(ready(robot, control.zc))
    gaze = GazeYaw(robot)
    loop = ControlLoop(
        sim,
        WholeBodyController(robot, dt=sim.params.control_period),
        settings=control,
        recorder=Recorder(robot),
        observers=[gaze],
    )
    perception = Perception("ideal", sim, "ball", radius=0.1)
    sensing = Sensing(scenario, perception, loop.recorder, occluded=0.3)
    feet = [loop.recorder.sole_pose(loop.q_ref, side) for side in SIDES]
    generator = PatternGenerator(*feet, zc=control.zc, timing=control.timing, dt=loop.dt)
    pattern = SearchPattern(turn=0.0)  # the gaze search alone
    look = LookPhase(loop, sensing, generator, pattern)
    verdict = loop.run(look)
    assert "did not find the target" in verdict.reason
    assert look.goal is None and not look.turned and not sim.status.fallen
    yaws = np.array(gaze.yaws)
    for bearing in pattern.bearings:  # each gaze point was looked at (its floor point)
        assert np.min(np.abs(yaws - bearing)) < 0.1, bearing
    assert yaws.max() > 1.1 and yaws.min() < -1.1
    assert min(gaze.down) > 0.3  # looking down at the floor all along, never up and back
    q = np.array(gaze.q)[:, 7:]
    assert np.all(q >= robot.lower_limits - 1e-6) and np.all(q <= robot.upper_limits + 1e-6)
    assert len(perception.updates) >= pattern.updates + 10  # it kept perceiving
    assert loop.t < pattern.updates * 0.1 + len(pattern.bearings) * pattern.hold


def test_a_target_that_is_nowhere_is_not_found_after_the_documented_search(robot):
    scenario = Hidden()
    sim = make_simulator("kinematic", robot, scenario)
    result = run(scenario, sim, sim_name="kinematic", perception="ideal")
    assert not result.success and not result.fell
    assert result.reason.startswith("ideal perception did not find the target: ")
    assert "turning 3.14 rad in place" in result.reason
    pattern = SearchPattern()
    steps = result.footsteps_executed
    assert len(steps) - 2 == 2 * math.ceil(pattern.turn / pattern.turn_step)  # the whole turn
    heading = stance_midpoint(steps[-2].pose, steps[-1].pose)[2]
    assert abs(abs(heading) - math.pi) < 1e-4  # it turned to look behind (measured soles)
    checks = check_footsteps([s.to_dict() for s in steps], robot.description, scenario)
    assert checks["step_violations"] == []  # the turning steps within the step limits
    assert result.sim_time > 10.0 and result.perception_updates[-1].estimate.t > 10.0


@pytest.mark.slow  # a 34 s run rendering both cameras at 10 Hz
def test_a_ball_behind_the_robot_is_found_by_the_search_and_reached_with_the_cameras():
    result = run_scenario("ball", sim="kinematic", perception="camera", target=(-2.0, 0.3, 0.1))
    assert result.success, result.reason
    first_seen = next(u.estimate.t for u in result.perception_updates if u.estimate.found)
    assert first_seen > 5.0  # after the gaze search, in the turn
    assert result.replans[0].t >= first_seen  # planned once seen


@pytest.mark.parametrize("target", [(-2.0, 0.5, 0.1), (-2.1846, -2.0433, 0.1)])
def test_a_ball_seen_behind_the_robot_is_faced_before_the_walk(target):
    # docs/reliability.md, class 16: seen at once (ideal perception) behind the feet, the plan
    # walked backward while turning and fell (8.1 s and 4.3 s); the gaze on the target during
    # a turn toward it fell too (11.2 s): the look turns in place, the gaze ahead of the turn
    result = run_scenario("ball", sim="kinematic", target=target)
    assert result.success, result.reason
    first = result.footsteps_executed[2]  # the first step is the turn's, not the plan's
    heading = math.atan2(target[1], target[0])
    assert abs(first.yaw) < abs(heading)
    assert result.replans[0].t > 0.0  # planned from the turned stance


def test_a_ball_placement_6_is_found_with_the_camera():
    # docs/reliability.md, class 4: the first stereo pair's size check rejected it
    result = run_scenario("ball", sim="kinematic", perception="camera", placement=6)
    assert result.success, result.reason
    assert result.replans[0].t <= 0.5  # within the look's first updates, no search


def test_a_ball_the_first_update_misses_is_found_a_few_updates_later(monkeypatch):
    # the first pair of images comes out blank (a dropped frame): the ball is in view, unseen
    real = Perception._images
    calls = []

    def first_blank(self, truth, poses):
        images, masks = real(self, truth, poses)
        calls.append(1)
        if len(calls) == 1:
            images = [np.zeros_like(image) for image in images]
        return images, masks

    monkeypatch.setattr(Perception, "_images", first_blank)
    result = run_scenario("ball", sim="kinematic", perception="camera")
    assert result.success, result.reason
    updates = result.perception_updates
    assert not updates[0].estimate.found and updates[0].in_view
    assert result.replans[0].t <= 0.5  # within the look's first updates, no search


def test_a_ball_in_view_is_planned_for_at_once():
    result = run_scenario("ball", sim="kinematic", perception="ideal")
    assert result.success
    assert result.replans[0].t == 0.0


@pytest.mark.parametrize("yaw", [math.inf, math.nan, 3.2, -4.0])
def test_a_start_yaw_outside_minus_pi_to_pi_is_refused(yaw):
    with pytest.raises(InvalidInput, match=r"start yaw must be in \[-pi, pi\]"):
        run_scenario("ball", sim="kinematic", start_yaw=yaw)


def test_a_robot_started_facing_away_finds_the_ball_and_reaches_it():
    # noisy perception measures only a target inside both images: out of view at the start
    result = run_scenario("ball", sim="kinematic", perception="noisy", start_yaw=2.5)
    assert result.success, result.reason
    start = result.footsteps_executed[:2]
    assert all(abs(f.yaw - 2.5) < 1e-3 for f in start)  # the feet turned with the robot
    assert not result.perception_updates[0].in_view
    assert result.replans[0].t > 1.0  # planned after the search found it


def test_a_sighting_during_the_turn_ends_it_standing():
    # ball sweep seed 3, run 12: seen during the turn, which then ended at the end of the pair
    # under way: the ZMP left the support polygon by 1.3 cm 0.03 s after the sighting
    result = run_scenario(
        "ball",
        sim="kinematic",
        perception="noisy",
        target=(2.0496, 1.3704, 0.1),
        start_yaw=-1.6816,
        seed=446340596,
        drift=0.0324,
    )
    assert not result.fell, result.reason
    assert result.success, result.reason
