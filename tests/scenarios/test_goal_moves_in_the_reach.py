"""The ball moving once the reach has begun (docs/reliability.md, class 5).

Before: the reach took no step and, once the palm was within ``occluded`` of the latest goal,
the goal froze (with ideal perception too, and for a ball that had rolled away), so the hand
went to where the ball had been. Now the occlusion is judged at each estimate and only for
perceptions that model the cameras, the hand follows small moves, and a goal that leaves the
stance's reach makes the robot stand up and plan again from its stance.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from locoman.control.activation import HandActivation
from locoman.perception.pipeline import Estimate
from locoman.perception.target import BALL
from locoman.planning import Replanner
from locoman.planning.replanner import ReplanResult
from locoman.scenarios import BallScenario, run_scenario
from locoman.scenarios.sensing import Sensing
from locoman.sim.objects import ObjectState

PALM = np.array([2.0, 0.0, 0.25])  # [m] a palm 5 cm above the default ball's top


class _Perception:
    """A perception ``name`` reporting the ball where the simulator has it (the truth)."""

    def __init__(self, name: str, ball: np.ndarray):
        self.name = name
        self.target = BALL
        self.ball = np.array(ball, dtype=float)
        self.simulator = SimpleNamespace(
            object_state=lambda name: ObjectState(name, self.ball, np.eye(3), np.zeros(3)),
            params=SimpleNamespace(control_period=0.005),
        )

    def update(self, t: float) -> Estimate:
        return Estimate(t, self.ball.copy(), self.ball.copy(), 0.0, True, covariance=None)

    def eye(self) -> np.ndarray:
        return np.array([0.0, 0.0, 1.5])


def _sensing(name: str) -> tuple[Sensing, _Perception]:
    perception = _Perception(name, [2.0, 0.0, 0.1])
    recorder = SimpleNamespace(palm=lambda q, hand: PALM.copy())
    sensing = Sensing(BallScenario(), perception, recorder, occluded=0.3)  # type: ignore[arg-type]
    assert sensing.start() is not None
    return sensing, perception


@pytest.mark.parametrize("name", ["camera", "noisy"])
def test_the_hand_hides_a_ball_under_it_but_not_one_that_rolled_away(name):
    sensing, perception = _sensing(name)
    perception.ball = np.array([2.02, 0.0, 0.1])  # under the palm: hidden, the goal stays
    sighting = sensing.update(0.1, np.zeros(1))
    assert sighting is not None and not sighting.new_goal
    np.testing.assert_allclose(sensing.goal.position, [2.0, 0.0, 0.1])
    perception.ball = np.array([2.3, 0.3, 0.1])  # rolled 0.42 m from the palm: seen again
    sighting = sensing.update(0.2, np.zeros(1))
    assert sighting is not None and sighting.new_goal
    np.testing.assert_allclose(sensing.goal.position, [2.3, 0.3, 0.1])


def test_ideal_perception_is_never_hidden_by_the_hand():
    sensing, perception = _sensing("ideal")
    perception.ball = np.array([2.02, 0.0, 0.1])
    sighting = sensing.update(0.1, np.zeros(1))
    assert sighting is not None and sighting.new_goal
    np.testing.assert_allclose(sensing.goal.position, [2.02, 0.0, 0.1])


def test_a_released_hand_ramps_out_and_enters_again_on_a_new_target():
    heuristic = HandActivation(threshold=0.05, ramp=0.5)
    assert heuristic.update(1.0, posture_error=0.01, armed=True) == 0.0
    assert heuristic.update(1.6, posture_error=0.01, armed=True) == 1.0
    heuristic.release(2.0)
    assert heuristic.event is None
    values = [heuristic.update(2.0 + k * 0.05, posture_error=0.01, armed=False) for k in range(12)]
    assert values[0] == 1.0 and values[-1] == 0.0  # smoothly out over the ramp
    assert np.all(np.diff(values) <= 0.0) and 0.0 < values[5] < 1.0
    heuristic.update(3.0, posture_error=0.2, armed=True)
    assert heuristic.event is None  # armed again, it waits for the posture
    heuristic.update(3.1, posture_error=0.01, armed=True)
    assert heuristic.event is not None and heuristic.event.time == 3.1


def _replan_reasons(result) -> list[str]:
    return [r.reason for r in result.replans]


def test_a_small_roll_during_the_reach_is_followed_by_the_hand():
    """A 3 cm roll once the hand is on its way (the default walk ends by about 7 s, the CoM
    arrives 3 s later): the hand follows, no new stance."""
    result = run_scenario("ball", sim="kinematic", move=(0.03, 0.0), move_at=10.2)
    assert result.success, result.reason
    np.testing.assert_allclose(result.grasp_point, [2.03, 0.0, 0.2], atol=1e-9)
    assert "goal left the reach" not in _replan_reasons(result)


@pytest.mark.parametrize(("move", "move_at"), [((0.35, 0.25), 10.2), ((-0.3, -0.3), 8.0)])
def test_a_ball_rolling_out_of_reach_during_the_reach_is_reached_from_a_new_stance(move, move_at):
    """The ball rolls 0.42 m away once the CoM has arrived (10.2 s) or during the transfer
    (8 s, toward the robot): the robot stands up, plans from its stance and reaches it."""
    result = run_scenario("ball", sim="kinematic", move=move, move_at=move_at)
    assert result.success, result.reason
    assert not result.fell
    np.testing.assert_allclose(result.grasp_point, [2.0 + move[0], move[1], 0.2], atol=1e-9)
    assert "goal left the reach" in _replan_reasons(result)


def test_sweep_seed_5_run_9_reaches_without_falling():
    """Sweep ball seed 5, run 9 (static ball): the drifted last landings were never replanned
    (the last replan failed: the drifted right foot on the ball's disc), the reach bent the
    legs toward a posture for other feet and the left knee's rate jumped to 9.5 rad/s: a fall
    at 10.46 s, ZMP 81 cm out."""
    result = run_scenario(
        "ball", sim="kinematic", placement=1963785770, seed=1428313226, drift=0.0384
    )
    assert result.success, result.reason


def test_a_walk_that_ends_off_its_final_posture_is_replanned_from_the_stance(monkeypatch):
    """Every replan of the walk fails, so the landings' drift is never replanned: the walk
    ends on feet the final posture was not planned for, and the reach is planned again from
    the stance it stands on."""

    def failing(self, **kwargs):
        return ReplanResult("failed", self.plan, "forced failure", False, 5.0, 0, self.strategy)

    monkeypatch.setattr(Replanner, "replan", failing)
    result = run_scenario("ball", sim="kinematic", seed=3, drift=0.04)
    assert result.success, result.reason
    assert "stance off the final posture" in _replan_reasons(result)


def test_the_robot_stands_up_from_a_reach_without_falling():
    """Sweep ball seed 5, run 20: the stand-up restarted the posture task from activation 0
    toward a standing posture 1.4 rad off, ramped the hand out toward a goal that had rolled on
    (the reach had chased it beyond ``reach_follow``) and regulated the momentum with nothing
    holding the arms and torso: the back knee ran to its limit and the robot fell 1.2 s into
    the stand-up, at 12.70 s. (Run 14 fell the same way; with main's later walk it no longer
    stands up.) That run's roll, (-0.74, 0.57) m, went back through the robot's feet; it now
    stops against them (class 17), so the ball rolls the mirrored way, away from the robot,
    out of the reach at the same time."""
    result = run_scenario(
        "ball",
        sim="kinematic",
        placement=1265151512,
        seed=596760231,
        drift=0.0428,
        move=(0.7353, -0.5689),
        move_at=11.2922,
        move_speed=0.5948,
    )
    assert not result.fell, result.reason
    assert result.success, result.reason
    assert "goal left the reach" in _replan_reasons(result)


@pytest.mark.parametrize(
    "options",
    [
        dict(  # ball sweep seed 5 run 35 (session 5's draws): fell at 20.0 s
            placement=396589529,
            seed=461542880,
            drift=0.0222,
            move=(-0.3888, -0.7218),
            move_at=8.0693,
            move_speed=0.1178,
        ),
        dict(  # session 7's ball sweep seed 5 run 33: a stance 0.297 m staggered, fell at 18.1 s
            seed=325114885,
            drift=0.0134,
            move=(0.7272, 0.2332),
            move_at=13.1672,
            move_speed=0.5044,
            planner_slowdown=4.4389,
            start_yaw=2.4336,
            target=(-2.5086, 1.4396, 0.1),
        ),
    ],
)
def test_a_walk_from_a_staggered_stance_steps_with_the_rear_foot_first(options):
    """docs/reliability.md, class 18: the ball rolled out of the reach; the reach's stance had
    the right foot 0.30 m ahead, the plan from it swung the front foot first, the CoM went over
    the rear foot, the front knee straightened before lift-off and the robot fell. The front
    foot now supports: the rear foot steps first."""
    result = run_scenario("ball", sim="kinematic", **options)
    assert not result.fell, result.reason
    assert result.success, result.reason
    assert "goal left the reach" in _replan_reasons(result)
