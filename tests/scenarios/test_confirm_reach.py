"""The reach ends only on a target the cameras saw (docs/reliability.md class 46): a settled
hand whose target has been unseen for longer than the tracker's gap lifts and looks."""

from __future__ import annotations

from dataclasses import replace
from functools import partial
from types import SimpleNamespace

import numpy as np
import pytest

from locoman.geometry import Footstep
from locoman.perception.pipeline import Estimate
from locoman.perception.target import BALL
from locoman.scenarios import BallScenario, ReplanSettings, RunSettings, run_scenario
from locoman.scenarios.phases import reach as reach_phase
from locoman.scenarios.phases.confirm import (
    Confirmation,
    Step,
    clear_of_sight,
    off_line_of_sight,
    stance_heading,
)
from locoman.scenarios.phases.reach import ReachPhase
from locoman.scenarios.result import RunResult
from locoman.scenarios.sensing import Sensing
from locoman.scenarios.settings import MAX_PLANNER_SLOWDOWN, ControlSettings
from locoman.sim.objects import ObjectState

GAP = 0.5  # [s]
LEFT_4, RIGHT_4 = (-0.1524, 0.2955, 1.1588), (0.0898, 0.4028, 1.1986)
"""The held soles (x [m], y [m], yaw [rad]) of MuJoCo ball seed 138 run 4's final stance."""
BALL_4 = np.array([0.2454, 0.6374, 0.1011])
"""Its ball's estimate at the lift [m]."""


def _confirmation(needed: bool = True) -> Confirmation:
    return Confirmation(needed=needed, gap=GAP, tolerance=0.01, lifts=2, wait=1.5, move=2.0)


def test_the_lift_clears_the_hands_occlusion_on_the_hands_side_of_the_stance():
    centre, top = np.array([2.0, 0.0, 0.1]), np.array([2.0, 0.0, 0.2])
    right = clear_of_sight(centre, top, 0.3, 0.0, "right")
    np.testing.assert_allclose(right, [2.0, -0.3 * np.sqrt(0.5), 0.2 + 0.3 * np.sqrt(0.5) + 0.1])
    assert np.linalg.norm(right - top) > 0.3  # `Sensing._hidden` drops no sighting there
    left = clear_of_sight(centre, top, 0.3, np.pi / 2, "left")  # facing +y: left is -x
    np.testing.assert_allclose(left[:2], [2.0 - 0.3 * np.sqrt(0.5), 0.0], atol=1e-12)


def test_the_lift_of_a_robot_leaning_over_the_ball_goes_away_from_its_body():
    # Class 86 (docs/reliability.md), MuJoCo ball seed 138 run 4 at its lift (42.8 s): the
    # stance's held soles, the ball's estimate and the cameras' midpoint as in its replay.
    # Taken normal to the line of sight, the lift went 0.16 m to the robot's left, across
    # the body (the cameras beyond the grasp point and to its right), the right elbow onto
    # the thigh, and the robot fell at 48.91 s.
    feet = [Footstep("left", *LEFT_4), Footstep("right", *RIGHT_4)]
    heading = stance_heading(feet)
    assert heading == pytest.approx(np.mean([LEFT_4[2], RIGHT_4[2]]), abs=1e-3)
    lifted = clear_of_sight(BALL_4, BALL_4 + np.array([0.0, 0.0, 0.1]), 0.3, heading, "right")
    centre = np.mean([LEFT_4[:2], RIGHT_4[:2]], axis=0)
    left = np.array([-np.sin(heading), np.cos(heading)])  # the stance's lateral axis

    def lateral(point):
        return float((np.asarray(point)[:2] - centre) @ left)

    assert lateral(lifted) == pytest.approx(lateral(BALL_4) - 0.3 * np.sqrt(0.5))  # outward
    assert lateral(lifted) < lateral(BALL_4) < 0.0  # the right hand's side, away from the body


def test_a_target_measured_under_the_palm_where_the_hand_settled_needs_no_lift():
    # Class 86: the ball measured with the palm over it, 2 mm from where the hand settled
    # 0.7 s later, beyond the gap; measured 3 cm off, or not under the palm: a lift
    assert _confirmation().may_end(0.7 + GAP, covered_off=0.002)
    assert not _confirmation().may_end(0.7 + GAP, covered_off=0.03)
    assert not _confirmation().may_end(0.7 + GAP)


def test_a_target_seen_within_the_gap_or_a_perception_that_sees_it_needs_no_lift():
    assert _confirmation().may_end(GAP)
    assert _confirmation(needed=False).may_end(10.0)
    assert not _confirmation().may_end(GAP + 0.1)


def test_a_sighting_where_the_hand_settled_confirms_it():
    c, settled = _confirmation(), np.array([1.0, 0.0, 0.2])
    c.lift(10.0, settled, settled, settled + np.array([0, 0, 0.4]))
    c.sighted(settled + np.array([0.004, 0.0, 0.0]))  # during the move up: kept for its end
    assert not c.due_back(11.9)  # the move up goes on
    np.testing.assert_allclose(c.hand(11.0), settled + np.array([0, 0, 0.2]))  # halfway (min-jerk)
    assert c.due_back(12.0) and c.confirmed
    c.back(12.0, settled)
    np.testing.assert_allclose(c.hand(14.0), settled + np.array([0, 0, 0.4]))  # above it
    c.home(15.9)
    assert c.step is Step.BACK
    np.testing.assert_allclose(c.hand(16.0), settled)  # then down onto it
    c.home(16.0)
    assert c.step is Step.IDLE and c.may_end(3.0)


def test_a_target_seen_moved_is_confirmed_again_at_most_lifts_times():
    c, settled = _confirmation(), np.zeros(3)
    c.lift(10.0, settled, settled, settled + np.array([0, 0, 0.4]))
    c.sighted(np.array([0.03, 0.0, 0.0]))
    assert c.due_back(12.0) and not c.confirmed
    c.back(12.0, [0.03, 0.0, 0.0])
    c.home(16.0)
    assert not c.may_end(3.0)  # settled on the moved target: seen again
    c.lift(15.0, [0.03, 0, 0], [0.03, 0, 0], [0.03, 0, 0.4])
    c.sighted(np.array([0.06, 0.0, 0.0]))
    assert c.due_back(17.0) and not c.confirmed
    c.back(17.0, [0.06, 0.0, 0.0])
    c.home(21.0)
    assert c.may_end(3.0)  # bounded: two lifts, then what it saw


def test_a_lift_that_sees_nothing_lifts_again_elsewhere_then_the_target_is_lost():
    # Class 88 (docs/reliability.md): before, a lift that saw nothing went back and the reach
    # ended on the old place (MuJoCo ball seed 143 run 0: 70.8 cm off, the ball rolled away
    # unseen in the wait)
    c = _confirmation()
    c.lift(10.0, np.zeros(3), np.zeros(3), [0, 0, 0.4])
    assert not c.due_back(12.0) and not c.due_back(13.4)
    c.frame(True)  # its place inside the images (the lifted arm covers it)
    assert c.due_back(13.5) and c.blind and not c.confirmed
    assert not c.may_end(5.0) and c.again  # a lift left: not an end
    c.lift(13.5, [0, 0, 0.4], c.settled_on, [0.2, 0, 0.4])  # elsewhere, from where it is
    assert not c.blind and c.count == 2
    np.testing.assert_allclose(c.hand(14.5), [0.1, 0, 0.4])  # on its way across
    assert not c.due_back(15.5) and not c.due_back(16.9)
    c.frame(True)
    assert c.due_back(17.0) and c.blind and not c.again and c.loses  # the last: lost
    assert c.bound == pytest.approx(4 * 2.0 + 1.5)


def test_a_blind_lift_whose_images_never_framed_the_targets_place_ends_the_reach():
    # G1's cameras do not see the ball at its feet (MuJoCo, camera, placement 3): its two
    # lifts saw nothing, the ball was taken as lost, and the search from the stance, looking
    # 1.8 m away, never found it again ("camera perception did not find the target")
    c = _confirmation()
    c.lift(10.0, np.zeros(3), np.zeros(3), [0, 0, 0.4])
    c.frame(False)
    assert not c.due_back(12.0)  # up at 12 s, it looks
    assert c.due_back(13.5) and c.blind and not c.again and not c.loses
    c.back(13.5, np.zeros(3))
    assert c.home(17.5) and c.may_end(5.0)  # what it has: the lift says nothing


def test_after_a_search_for_a_target_the_lifts_could_not_see_a_blind_lift_ends_the_reach():
    c = Confirmation(
        needed=True, gap=GAP, tolerance=0.01, lifts=2, wait=1.5, move=2.0, searches=False
    )
    c.lift(10.0, np.zeros(3), np.zeros(3), [0, 0, 0.4])
    assert not c.due_back(12.0)  # up at 12 s, it looks
    c.frame(True)
    assert c.due_back(13.5) and c.blind and not c.again and not c.loses
    c.back(13.5, np.zeros(3))
    assert c.home(17.5) and c.may_end(5.0)  # as before class 88's lift elsewhere


class _Stub:
    """Accepts any call and any attribute (the reach's controller in `_reaches`)."""

    def __getattr__(self, name):
        return self

    def __call__(self, *args, **kwargs):
        return self


def _reaches(
    count: int, lifts: int, ball: np.ndarray, framed: bool = True
) -> list[tuple[int, bool, bool]]:
    """``count`` reaches of a ``ball`` (3,) [m] that the cameras never see while the hand is
    lifted (its place inside their images, ``framed``, or not), each from the same stance,
    through the reach's own lift and confirmation steps (`ReachPhase._lift`, `_confirming`)
    for ``lifts`` lifts: per reach (its lifts, the target lost at its end, whether it may end
    then). A lost target is found again where it was (the
    stand-up's sighting, as the search's `Sensing.look` clears `lost`)."""
    perception = _BlindCameras(ball, framed)
    recorder = SimpleNamespace(palm=lambda q, hand: ball + np.array([0.0, 0.0, 0.1]))
    sensing = Sensing(BallScenario(), perception, recorder, occluded=0.3)  # type: ignore[arg-type]
    assert sensing.start() is not None
    settings = replace(ControlSettings(), confirm_lifts=lifts)
    loop = SimpleNamespace(controller=_Stub(), settings=settings, extra_time=0.0)
    out, t = [], 10.0
    for _ in range(count):
        goal = sensing.goal
        reach = SimpleNamespace(
            loop=loop,
            sensing=sensing,
            confirm=reach_phase._confirmation(sensing, settings),
            footprints=[Footstep("left", *LEFT_0), Footstep("right", *RIGHT_0)],
            aimed=goal.grasp_point,
            rested=goal.grasp_point,
            planned=goal.grasp_point,
            balanced=False,
        )
        reach._lift_elsewhere = partial(ReachPhase._lift_elsewhere, reach)
        ReachPhase._lift(reach, t, goal)  # type: ignore[arg-type]
        while reach.confirm.busy and not sensing.lost:
            t += 0.005
            reach.confirm.frame(perception.frames(goal.position))  # as `ReachPhase.tick`
            ReachPhase._confirming(reach, t, goal)  # type: ignore[arg-type]
        ended = not sensing.lost and reach.confirm.may_end(t - 9.0)
        out.append((reach.confirm.count, sensing.lost, ended))
        sensing.lost = False  # found again where it was
        t += 10.0
    assert loop.extra_time == pytest.approx(sum(n for n, _, _ in out) * reach.confirm.bound)
    return out


class _BlindCameras:
    """A camera perception that shows the ``ball`` (3,) [m] at the start only: then neither
    found nor its place shown (the lifted arm covers it, MuJoCo ball seed 143 runs 0, 3),
    its place inside the images if ``framed`` (else out of them, G1's ball at its feet)."""

    name = "camera"

    def __init__(self, ball: np.ndarray, framed: bool):
        self.target = BALL
        self.ball = np.array(ball, dtype=float)
        self.framed = framed
        self.estimator = SimpleNamespace(period=0.1, reset=lambda: None)
        state = ObjectState("ball", self.ball, np.eye(3), np.zeros(3))
        self.simulator = SimpleNamespace(
            object_state=lambda name: state, params=SimpleNamespace(control_period=0.005)
        )

    def update(self, t: float) -> Estimate:
        return Estimate(t, self.ball.copy(), self.ball.copy(), 0.0, True, covariance=None)

    def eye(self) -> np.ndarray:
        return EYE_0

    def frames(self, position: np.ndarray) -> bool:
        return self.framed


def test_lifts_that_never_see_the_ball_lose_it_once_in_a_run_not_at_every_reach():
    # Class 88's fix (session 14's patch) took the target as lost at every reach whose two
    # lifts saw nothing: MuJoCo ball seed 143 run 3 (a ball hidden by the lifted arm where
    # the hand had settled) stood up, saw it there again, reached it from the same stance and
    # lifted blind again, every 14.25 s, each reach extending the time limit by its two
    # lifts' 19 s: a run without end (replayed to 150 s simulated, the limit 240 s and
    # receding). Drawn: 1 to 3 lifts a reach, 2 to 5 reaches, any ball near run 0's.
    rng = np.random.default_rng(8803)
    for _ in range(6):
        lifts, count = int(rng.integers(1, 4)), int(rng.integers(2, 6))
        ball = BALL_0 + np.array([*rng.uniform(-0.1, 0.1, 2), 0.0])
        reaches = _reaches(count, lifts, ball)
        assert reaches[0] == (lifts, True, False)  # lifted elsewhere, then lost: a search
        assert reaches[1:] == [(1, False, True)] * (count - 1)  # blind: ends on what it has
        # the place out of the images: no lift says anything, each reach ends on what it has
        assert _reaches(count, lifts, ball, framed=False) == [(1, False, True)] * count


LEFT_0, RIGHT_0 = (0.7393, -0.5601, -0.4831), (0.5784, -0.7952, -0.5280)
"""The held soles (x [m], y [m], yaw [rad]) of MuJoCo ball seed 143 run 0's final stance."""
BALL_0, EYE_0 = np.array([0.7344, -1.0135, 0.1]), np.array([0.471, -1.293, 0.924])
"""Its ball and the cameras' midpoint in its lift's look (13.2 s) [m]."""


def _off_line(point, eye, grasp_point):
    """[m] from ``point`` to the line of sight from ``eye`` through ``grasp_point``."""
    sight = (grasp_point - eye) / np.linalg.norm(grasp_point - eye)
    offset = np.asarray(point) - eye
    return float(np.linalg.norm(offset - (offset @ sight) * sight))


def test_the_lift_elsewhere_of_a_robot_leaning_sideways_over_the_ball_leaves_the_line_of_sight():
    # Class 88: the cameras 0.63 m to the right of the stance's centre, beyond the ball on
    # the right hand's side; the lift to that side put the palm 6 cm from the line of sight
    # (the wrist 5 cm) and the arm hid the ball for the whole look
    feet = [Footstep("left", *LEFT_0), Footstep("right", *RIGHT_0)]
    top, body = BALL_0 + np.array([0.0, 0.0, 0.1]), np.mean([LEFT_0[:2], RIGHT_0[:2]], axis=0)
    first = clear_of_sight(BALL_0, top, 0.3, stance_heading(feet), "right")
    assert _off_line(first, EYE_0, top) < 0.07
    elsewhere = off_line_of_sight(BALL_0, top, 0.3, EYE_0, body)
    assert _off_line(elsewhere, EYE_0, top) > 0.25


def test_the_lift_elsewhere_is_off_the_line_of_sight_away_from_the_body():
    # 200 draws of any stance, ball and cameras: a ball within 0.8 m of the stance's centre,
    # the cameras within 0.8 m of it horizontally, 0.6 to 1.6 m up
    rng = np.random.default_rng(88)
    for _ in range(200):
        body = rng.uniform(-3.0, 3.0, 2)
        ball = np.array([*(body + _within(rng, 0.8)), 0.1])
        top = ball + np.array([0.0, 0.0, 0.1])
        eye = np.array([*(body + _within(rng, 0.8)), rng.uniform(0.6, 1.6)])
        lifted = off_line_of_sight(ball, top, 0.3, eye, body)
        assert _off_line(lifted, eye, top) >= 0.3 * np.sqrt(0.5) - 1e-9
        assert np.linalg.norm(lifted - top) > 0.3  # `Sensing._hidden` drops no sighting there
        assert (lifted[:2] - top[:2]) @ (top[:2] - body) >= -1e-12  # not toward the body
        assert lifted[2] == pytest.approx(top[2] + 0.3 * np.sqrt(0.5) + 0.1)


def _within(rng, radius):
    """A point (2,) drawn uniformly in the disc of ``radius`` [m] about the origin."""
    angle, r = rng.uniform(-np.pi, np.pi), radius * np.sqrt(rng.uniform())
    return r * np.array([np.cos(angle), np.sin(angle)])


@pytest.mark.slow  # kinematic runs with synthetic images, about 12 and 20 s simulated
@pytest.mark.parametrize("draw", range(3))
def test_a_ball_rolled_under_the_settling_hand_is_reached_where_it_went_within_the_lifts_bound(
    draw,
):
    """The default ball (camera perception, kinematic) rolls while the palm, within
    `occluded` of it, hides it: a roll drawn at random (any heading, 2 to 40 cm, 0.1 to 1
    m/s) from 10.0 to 11.2 s, about the hand's settle (at 11.1 s before the fix), and a
    planner slowdown drawn in the envelope's [1, 10]; a hand that settles before the roll,
    on the ball measured under the palm, ends the reach there (the patch of session 13 lifted
    it and looked for 9 s at a ball that had not moved).
    Before, the reach settled on the ball's old place and ended there (draw 0: 4.9 cm off).
    The run's limit set to the first settle (the run without lifts ends there), the lifts
    must end within the bound each adds (`Confirmation.bound`): with the momentum balanced
    from the lift on, draw 0's second return took 5.2 s to settle, and the run 30.73 s, past
    its 30.2 s. Both runs replay the draw's recorded replan times (`REPLAN_MS`): on measured
    ones, the run with lifts made other replans than the run without, its first settle came
    later than the other's and past the limit before any lift, under load only (draw 2:
    "did not settle within 24.425 s", 10 ms being the margin)."""
    rng = np.random.default_rng([46, draw])
    heading, length = rng.uniform(-np.pi, np.pi), rng.uniform(0.02, 0.4)
    roll = {
        "move": (length * np.cos(heading), length * np.sin(heading)),
        "move_at": float(rng.uniform(10.0, 11.2)),
        "move_speed": float(rng.uniform(0.1, 1.0)),
        "planner_slowdown": float(rng.uniform(1.0, MAX_PLANNER_SLOWDOWN)),
    }
    unconfirmed = _run(roll, REPLAN_MS[draw], confirm_lifts=0)  # ends at the first settle
    result = _run(roll, REPLAN_MS[draw], max_time=unconfirmed.sim_time + 0.01)
    assert len(result.replans) - 1 <= len(REPLAN_MS[draw])  # none on a measured time
    if unconfirmed.sim_time < roll["move_at"]:  # settled on it before it rolled (draw 1):
        # measured under the palm where the hand settled, it needs no lift (class 86)
        assert result.sim_time == unconfirmed.sim_time and result.success, result.reason
        return
    truth = result.perception_updates[-1].estimate.truth
    np.testing.assert_allclose(truth[:2], np.array([2.0, 0.0]) + roll["move"], atol=2e-3)
    assert result.success, result.reason


REPLAN_MS = {
    0: (11.1, 2.5, 11.2, 3.4, 2.2, 1.8),
    1: (8.6, 8.3, 29.1, 20.8, 14.0, 7.8, 63.5),
    2: (2.3, 17.6, 6.5, 2.6, 5.2, 6.5, 53.1, 35.7, 21.7, 22.7, 2.3, 4.5),
}
"""Each draw's replan compute times [ms] (`ReplanSettings.compute_ms`), recorded on a run of
it with lifts (branch ``ball14``, `uptime` load 6 to 10)."""


def _run(roll: dict, times: tuple[float, ...], **control) -> RunResult:
    """The default camera ball run, kinematic, with ``roll``, its replans counting ``times``,
    and these `ControlSettings`."""
    settings = RunSettings(
        control=replace(ControlSettings(), **control),
        replanning=ReplanSettings(compute_ms=times),
    )
    return run_scenario("ball", sim="kinematic", perception="camera", settings=settings, **roll)
