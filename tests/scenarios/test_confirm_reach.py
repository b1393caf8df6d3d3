"""The reach ends only on a target the cameras saw (docs/reliability.md class 46): a settled
hand whose target has been unseen for longer than the tracker's gap lifts and looks."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from locoman.scenarios import RunSettings, run_scenario
from locoman.scenarios.phases.confirm import Confirmation, Step, clear_of_sight
from locoman.scenarios.result import RunResult
from locoman.scenarios.settings import ControlSettings

GAP = 0.5  # [s]


def _confirmation(needed: bool = True) -> Confirmation:
    return Confirmation(needed=needed, gap=GAP, tolerance=0.01, lifts=2, wait=1.5, move=2.0)


def test_the_lift_clears_the_hands_occlusion_and_the_line_of_sight_on_the_hands_side():
    centre, top, eye = np.array([2.0, 0.0, 0.1]), np.array([2.0, 0.0, 0.2]), np.zeros(3)
    right = clear_of_sight(centre, top, 0.3, eye + np.array([0.0, 0.0, 1.4]), "right")
    np.testing.assert_allclose(right, [2.0, -0.3 * np.sqrt(0.5), 0.2 + 0.3 * np.sqrt(0.5) + 0.1])
    assert np.linalg.norm(right - top) > 0.3  # `Sensing._hidden` drops no sighting there
    left = clear_of_sight(centre, top, 0.3, eye, "left")
    assert left[1] == pytest.approx(0.3 * np.sqrt(0.5))  # beside the line of sight, outward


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


def test_a_lift_that_sees_nothing_goes_back_after_its_wait_and_ends_the_reach():
    c = _confirmation()
    c.lift(10.0, np.zeros(3), np.zeros(3), [0, 0, 0.4])
    assert not c.due_back(12.0) and not c.due_back(13.4)
    assert c.due_back(13.5) and c.blind and not c.confirmed
    c.back(13.5, np.zeros(3))
    c.home(17.5)
    assert c.may_end(5.0)
    assert c.bound == pytest.approx(4 * 2.0 + 1.5)


@pytest.mark.slow  # kinematic runs with synthetic images, about 12 and 20 s simulated
@pytest.mark.parametrize("draw", range(3))
def test_a_ball_rolled_under_the_settling_hand_is_reached_where_it_went_within_the_lifts_bound(
    draw,
):
    """The default ball (camera perception, kinematic) rolls while the palm, within
    `occluded` of it, hides it: a roll drawn at random (any heading, 2 to 40 cm, 0.1 to 1
    m/s) from 10.0 to 11.2 s, about the hand's settle (at 11.1 s before the fix).
    Before, the reach settled on the ball's old place and ended there (draw 0: 4.9 cm off).
    The run's limit set to the first settle (the run without lifts ends there), the lifts
    must end within the bound each adds (`Confirmation.bound`): with the momentum balanced
    from the lift on, draw 0's second return took 5.2 s to settle, and the run 30.73 s, past
    its 30.2 s."""
    rng = np.random.default_rng([46, draw])
    heading, length = rng.uniform(-np.pi, np.pi), rng.uniform(0.02, 0.4)
    roll = {
        "move": (length * np.cos(heading), length * np.sin(heading)),
        "move_at": float(rng.uniform(10.0, 11.2)),
        "move_speed": float(rng.uniform(0.1, 1.0)),
    }
    unconfirmed = _run(roll, confirm_lifts=0)  # ends at the first settle
    result = _run(roll, max_time=unconfirmed.sim_time + 0.01)
    truth = result.perception_updates[-1].estimate.truth
    np.testing.assert_allclose(truth[:2], np.array([2.0, 0.0]) + roll["move"], atol=2e-3)
    assert result.success, result.reason


def _run(roll: dict, **control) -> RunResult:
    """The default camera ball run, kinematic, with ``roll`` and these `ControlSettings`."""
    settings = RunSettings(control=replace(ControlSettings(), **control))
    return run_scenario("ball", sim="kinematic", perception="camera", settings=settings, **roll)
