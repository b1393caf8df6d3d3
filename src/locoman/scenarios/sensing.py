"""Perception in the run's loop: the estimate at its rate, the goal it gives, and whether it
moved enough to replan.

At each perception update the object is where the world has it (a scripted roll is written
after every control period by the loop's `ScriptedRoll`, whatever the phase); the estimate
becomes the new `Goal` if the scene leaves the object in sight of the cameras
(`Scenario.visible`) and the hand does not hide it (`Scenario.hand_hides_target`: the palm of
the controller's configuration within ``occluded`` of the estimate's grasp point, for a
perception that models the cameras; ``ideal`` perception is the ground truth, never hidden),
conditioned on the object's height when the scene fixes it (`Scenario.resting_height`: a ball
on the ground); the `ReplanTrigger` says whether its grasp point moved enough to replan. The
occlusion is judged at the estimate, not at the latest goal: a ball that rolls away from the
hand comes out from under it (judged at the latest goal, the goal stayed frozen where the ball
had been). A scenario's `Predictor` (the falling balloon's landing point) is fed each update's
measurement when it found the target; the goal's grasp point is then taken where it predicts
the hand meets the object.

A target that is not where it is estimated is lost (`Sensing.lost`; only for a scenario whose
object may move away, `Scenario.searched_when_lost`): ``lost_after`` updates in a row whose
images show the estimate's place clear of the robot's own body and of the palm
(`Perception.shows`) measure nothing there. The estimator then forgets the target (the next
sighting starts afresh, wherever it is) and the phases search for it again (`Approach`).
Before, a ball that rolled out of view stayed estimated where it had been, and the robot
reached into the air there (docs/reliability.md, class 25).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from locoman.errors import LocomanError
from locoman.perception.filter import ReplanTrigger
from locoman.perception.pipeline import Estimate
from locoman.perception.support import at_height
from locoman.scenarios.goal import Goal
from locoman.scenarios.perceive import Perception
from locoman.scenarios.recorder import Recorder
from locoman.scenarios.scenario import Scenario


@dataclass(frozen=True)
class Sighting:
    """One perception update.

    Attributes:
        new_goal: the estimate became the goal (in sight, not hidden by the hand).
        moved: ... and its grasp point moved enough to replan (`ReplanTrigger`).
        palm: (3,) the palm point at the controller's configuration [m].
        measured: ... and this update's measurement made it (`Estimate.accepted`; else the
            goal is the filter's prediction).
    """

    new_goal: bool
    moved: bool
    palm: np.ndarray
    measured: bool = False


class Sensing:
    """The target's estimate through ``perception`` and the run's latest `Goal`.

    Args:
        scenario: the hooks that make a goal of an estimate.
        perception: the estimator on the simulator.
        recorder: measures the palm point.
        occluded: the hand hides the object within this distance of the grasp point [m].
        lost_after: updates in a row that should have seen the target and did not, after
            which it is lost (see the module).
    """

    def __init__(
        self,
        scenario: Scenario,
        perception: Perception,
        recorder: Recorder,
        *,
        occluded: float,
        lost_after: int = 5,
    ):
        self.scenario = scenario
        self.perception = perception
        self.recorder = recorder
        self.occluded = occluded
        self.trigger = ReplanTrigger()  # its first update, once the target is in sight, replans
        self.predictor = scenario.predictor()  # None: the hand goes where the object is
        self.latest: Goal | None = None  # the latest goal, None before one is known
        self._last: float | None = None
        self.lost_after = lost_after
        self.missed = 0  # updates in a row that should have seen the target and did not
        self.lost = False  # the target is not where it was estimated: search for it
        self.seen_at: float | None = None  # when an update last measured the goal [s]
        # the grasp point [m] of the latest measurement, if the palm was over the object
        # then (`covered`); None: the latest was not
        self.covered: np.ndarray | None = None
        # the reach's lifts took the target as lost once in the run, seen from neither of two
        # places (`forget`, ``unseen``): the lifts of a later reach do not again (`Confirmation`)
        self.lost_unseen = False

    @property
    def goal(self) -> Goal:
        """The latest goal (`start` found the first)."""
        if self.latest is None:
            raise LocomanError("the run has no goal: Sensing.start found none")
        return self.latest

    def start(self) -> Goal | None:
        """The goal at time 0: the estimate if the target is in sight, else where the scenario
        assumes it (`Scenario.assumed_position`); None when there is neither (`look` goes on)."""
        seen = self.look(0.0)
        if seen is not None:
            return seen
        assumed = self.scenario.assumed_position()  # hidden: head for where it should be
        eye = self.perception.eye()
        self.latest = None if assumed is None else self._make(assumed, eye)
        return self.latest

    def look(self, t: float) -> Goal | None:
        """Update perception at time ``t`` [s] before any goal is
        known: the goal if this update sees the target, else None (none due, or not seen)."""
        estimate = self._perceive(t)
        if estimate is None:
            return None
        eye = self.perception.eye()
        seen = self._sighted(estimate, eye)
        if seen is None:
            return None
        self.missed, self.lost = 0, False
        if estimate.accepted:
            self.seen_at = t
        self._predict(estimate)
        self.latest = self._make(seen, eye, estimate.covariance)
        self.trigger.update(t, self.latest.grasp_point, estimate.covariance)
        return self.latest

    def update(self, t: float, q_ref: np.ndarray) -> Sighting | None:
        """Update perception at time ``t`` [s], the controller
        at ``q_ref`` (nq,); None when no update is due (or one was made at ``t`` already)."""
        estimate = self._perceive(t)
        if estimate is None:
            return None
        scenario = self.scenario
        palm = self.recorder.palm(q_ref, scenario.hand)
        self._check_lost(estimate, palm)
        eye = None if estimate.position is None else self.perception.eye()
        seen = None if eye is None else self._sighted(estimate, eye)
        if seen is None or eye is None:
            return Sighting(False, False, palm)
        self._predict(estimate)
        goal = self._make(seen, eye, estimate.covariance)
        if estimate.accepted:
            self.covered = goal.grasp_point if _over(palm, goal) else None
        if self._hidden(palm, goal):
            return Sighting(False, False, palm)
        self.latest = goal
        if estimate.accepted:
            self.seen_at = t
        moved = self.trigger.update(t, goal.grasp_point, estimate.covariance)
        return Sighting(True, moved, palm, estimate.accepted)

    def gaze(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """(point [m], velocity [m/s]) for the gaze at ``t`` [s]: the latest goal's gaze
        point, carried to ``t`` as the estimator's filter predicts the target
        (`TargetFilter.extrapolate`: between two updates, and coasting after the last
        sighting), seen from the goal's eye (`Scenario.gaze_point`); its velocity by a finite
        difference over ``_CARRY``. Still at the goal's gaze point without a filter
        (``ideal``)."""
        goal = self.goal
        target_filter = self.perception.estimator.filter
        now = None if target_filter is None else target_filter.extrapolate(t)
        if target_filter is None or now is None:
            return goal.gaze_point, np.zeros(3)
        then = target_filter.extrapolate(t + _CARRY)
        assert then is not None
        seen, scenario = self.perception.target.seen_point, self.scenario
        point = scenario.gaze_point(goal.eye, seen(now[0]))
        ahead = scenario.gaze_point(goal.eye, seen(then[0]))
        return point, (ahead - point) / _CARRY

    @property
    def moving(self) -> bool:
        """Whether the estimator's filter holds the target moving (`TargetFilter.moving`: a
        significant velocity, held to zero once its coast after the last measurement has
        ended); False without a filter (``ideal``)."""
        target_filter = self.perception.estimator.filter
        return target_filter is not None and target_filter.moving

    def unseen_for(self, t: float) -> float:
        """[s] since an update last measured the goal, at ``t`` [s] (inf before any: a goal
        assumed, `Scenario.assumed_position`)."""
        return float("inf") if self.seen_at is None else t - self.seen_at

    def covered_off(self, grasp_point: np.ndarray) -> float:
        """[m] from ``grasp_point`` (3,) [m] to the grasp point of the latest measurement if
        the palm was over the object then (inf if it was not: `covered`)."""
        if self.covered is None:
            return float("inf")
        return float(np.linalg.norm(self.covered - np.asarray(grasp_point, dtype=float)))

    def _check_lost(self, estimate: Estimate, palm: np.ndarray) -> None:
        """Count ``estimate`` (the palm at ``palm`` (3,) [m]) toward the target's loss: found
        resets the count, a miss where the images show the estimate's place adds to it; at
        ``lost_after`` the target is lost and the estimator forgets it (see the module)."""
        if not self.scenario.searched_when_lost:
            return
        if estimate.found:
            self.missed, self.lost = 0, False
            return
        position = estimate.position
        if position is None:
            return
        near_palm = float(np.linalg.norm(palm - position)) < self.occluded
        if near_palm or not self.perception.shows(position):
            return
        if not self.scenario.visible(self.perception.eye(), position):
            return
        self.missed += 1
        if self.missed >= self.lost_after:
            self.forget()

    def forget(self, unseen: bool = False) -> None:
        """Take the target as lost: the estimator forgets it (the next sighting starts afresh,
        wherever it is) and the phases search for it (see the module); ``unseen``: because the
        reach's lifts saw nothing, its place never shown (`lost_unseen`)."""
        self.missed, self.lost = 0, True
        self.lost_unseen = self.lost_unseen or unseen
        self.perception.estimator.reset()

    def _hidden(self, palm: np.ndarray, goal: Goal) -> bool:
        """Whether the palm at ``palm`` (3,) [m] hides the object estimated as ``goal`` from
        cameras (see the module)."""
        if not self.scenario.hand_hides_target or self.perception.name == "ideal":
            return False
        return float(np.linalg.norm(palm - goal.grasp_point)) < self.occluded

    def _predict(self, estimate: Estimate) -> None:
        """Feed the predictor, if any, the measurement of ``estimate`` if it found the target."""
        if self.predictor is None or not estimate.found:
            return
        measured = estimate.measurement is not None
        position = estimate.measurement if measured else estimate.position
        covariance = estimate.measurement_covariance if measured else estimate.covariance
        if position is not None:
            self.predictor.observe(estimate.t, position, covariance)

    def _perceive(self, t: float) -> Estimate | None:
        """The perception update due at ``t`` [s] (None when none is due, or one was made at
        ``t`` already)."""
        if self._last is not None and t == self._last:
            return None
        self._last = t
        return self.perception.update(t)

    def _sighted(self, estimate: Estimate | None, eye: np.ndarray) -> np.ndarray | None:
        """The estimated position [m] if there is one and the scene leaves the object in
        sight of the cameras at ``eye`` (`Scenario.visible`), else None."""
        position = None if estimate is None else estimate.position
        if position is None:
            return None
        sim = self.perception.simulator
        truth = np.asarray(sim.object_state(self.scenario.target_object).position, dtype=float)
        return position if self.scenario.visible(eye, truth) else None

    def _make(
        self, position: np.ndarray, eye: np.ndarray, covariance: np.ndarray | None = None
    ) -> Goal:
        """The goal of the object estimated at ``position`` (3,) [m] with ``covariance`` (3, 3)
        [m^2] (if known), given its known height (`Scenario.resting_height`)."""
        height = self.scenario.resting_height()
        if height is not None and covariance is not None:
            position = at_height(position, covariance, height)
        aim = None if self.predictor is None else self.predictor.landing(position)
        return Goal.of(self.scenario, position, eye=eye, target=self.perception.target, aim=aim)


_CARRY = 1e-3
"""[s] the finite-difference step of the gaze point's velocity (`Sensing.gaze`)."""


def _over(palm: np.ndarray, goal: Goal) -> bool:
    """Whether the palm at ``palm`` (3,) [m] is over the object estimated as ``goal``: within
    the object's radius (its grasp point's distance from its centre) of the grasp point."""
    radius = float(np.linalg.norm(goal.grasp_point - goal.position))
    return float(np.linalg.norm(palm - goal.grasp_point)) <= radius
