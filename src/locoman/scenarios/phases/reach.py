"""The reach (the paper's upper-body tasks "at the final step"): the feet stay, the CoM and the
waist move to the final posture of the walk's latest plan (`ReachTransfer`), the posture task
turns to that posture (kept ``limit_margin`` inside the joint limits) and the gaze leaves (the
final posture looks where the planner made it look), or, in a scenario that watches its
target (`Scenario.watched_in_reach`: a balloon changes its landing point until it is down),
stays on the goal's gaze point, the posture's neck turned to it at every sighting
(docs/reliability.md class 53), the gaze carried at every period where the estimator's filter
predicts it, with its velocity as feedforward (`Sensing.gaze`; held between the 10 Hz updates
and closing at ``gain * error`` alone, it lagged the falling balloon until the balloon's disc
left the images: class 78); the stabilizer is released, its
corrections fading out over the transfer (with the CoM over one foot it unloaded the other and
the robot crept about its stance foot). While the reach lasts, the controller's law keeps the
knees as bent as the planner keeps the final posture's (`keep_knees_bent`): the transfer's path
straightened a rear knee on its bend to the singular leg (docs/reliability.md, class 56), and
the posture closes its error no faster than the scenario's `Scenario.reach_posture_speed`
(with the momentum out, a wall reach's posture 2.8 rad away moved the ZMP out: class 83).

Once the CoM and the waist have arrived the hand is armed on the goal's grasp point; it enters
once the posture error is below its threshold. At each perception update the hand target is
the latest goal's grasp point, less the offset of the measured palm from the controller's (what
the servos leave off: none in the kinematic simulator; cut to ``reach_bound``, as a palm that
does not follow winds it up: docs/reliability.md class 99), the goal taken at most ``reach_bound``
(x, y) from the plan's palm target: the stance was planned for that target, and arms chasing
a goal that left it (a balloon drifting in the wind) toppled the robot; for a target that
rolls (`Scenario.target_rolls`) the hand's target glides there over a perception period
(`Glide`: stepped, the arm's momentum put the ZMP out, docs/reliability.md class 92). Done
when the CoM has arrived, the hand task is in and its error below ``stop_error`` and the
robot has stopped (unless the scenario ends itself: `Scenario.ends_when_settled`), for a
rolling target the hand aims at the latest goal (`_chasing`, class 91), and the estimate is
not moving
(`Sensing.moving`: a ball that rolls from under the palm is hidden by the hand until 0.3 m away,
`Sensing`; the run ended settled on its old place, 28 cm from it by the end; docs/reliability.md,
class 26) and, for a target that may move unseen, the cameras saw it within the tracker's gap
(`Confirmation`: else the hand lifts clear of it, the gaze on it, and goes back to it once
seen; its place shown empty, it is lost: docs/reliability.md class 46; seen from neither of
two lifts, it is lost too: class 88); or at a fall, a watch's verdict or the time limit.

The final posture is the plan's for one grasp point: the hand follows a goal that moves up to
``reach_follow`` from it. Once the CoM has arrived and the goal is farther on two updates in a
row (one is not enough: noise), and, for a rolling target, the robot is still (the
stand-up takes the hand out at once, class 92), the phase ends with ``left`` set: the object
has left the stance's reach, the run stands up and plans again from the stance (`Approach`;
not for a scenario without `Scenario.stands_up_in_reach`: the hands follow, within ``reach_bound``).
Before, the hand chased a ball rolling away from a stance that takes no step, and the robot
fell over it. In such a scenario a goal that moves beyond ``reach_follow`` of the posture's
grasp point before the transfer has arrived (the reach not yet committed) is planned again
from the stance (``restep``, `Approach`): a plan without a step, once its compute time has
passed, turns the CoM's transfer (from where it is, to arrive as planned or `RETARGET`
later) and the posture to its final posture (the waist keeps its path); a plan with steps
is refused, the hands follow (docs/reliability.md class 39: a balloon's landing point moving
on after a short walk).
A target lost once the CoM has arrived (`Sensing.lost`) ends the phase with
``left`` set too: the run searches for it from the stance.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from contextlib import suppress
from dataclasses import replace

import numpy as np
import pinocchio as pin

from locoman.control.activation import Ramp
from locoman.control.controller import walking_waist
from locoman.control.reach_transfer import ReachTransfer
from locoman.errors import InvalidInput
from locoman.geometry import Footstep
from locoman.perception.gaze import gaze_posture, neck_joints
from locoman.planning import Plan
from locoman.robots import SIDES, Robot
from locoman.scenarios.goal import Goal
from locoman.scenarios.loop import ControlLoop, Reference
from locoman.scenarios.phases.base import out_of_time
from locoman.scenarios.phases.confirm import (
    Confirmation,
    clear_of_sight,
    off_line_of_sight,
    stance_heading,
)
from locoman.scenarios.phases.glide import Glide
from locoman.scenarios.result import Replan, ReplanEvent
from locoman.scenarios.sensing import Sensing
from locoman.scenarios.settings import ControlSettings
from locoman.scenarios.verdict import Verdict
from locoman.walking import WalkSample

_NONE = np.zeros(3)
RETARGET = 1.0
"""[s] the shortest transfer to a posture planned again in the reach (`ReachPhase.restep`)."""
Restep = Callable[[Plan], tuple[Plan | None, float, str]]
"""A plan from the stance for the latest goal, warm-started at a plan's final posture: the new
plan (None: failed), its compute time [ms] and why it failed."""


class ReachPhase:
    """Reach the goal from the walk's end (see the module).

    Args:
        loop: the run's control loop.
        sensing: the target's estimate and the latest goal.
        final: the plan walked, whose final posture and CoM the reach goes to.
        start: the walk's last reference (the transfer starts from it, at the loop's time).
        footprints: the footprints the walk ended on (for the observers).
        restep: plans again from the stance while the transfer is under way (see the
            module); None: never.
        knee_bend: the controller's law keeps the knees this bent [rad] while the reach
            lasts, as the planner keeps the final posture's (a knee bent less where the reach
            starts or in that posture keeps its bend: `keep_knees_bent`); None: the limits.
    """

    def __init__(
        self,
        loop: ControlLoop,
        sensing: Sensing,
        final: Plan,
        start: WalkSample,
        footprints: Sequence[Footstep],
        restep: Restep | None = None,
        knee_bend: float | None = None,
    ):
        self.loop = loop
        self.sensing = sensing
        self.footprints = footprints
        settings, ctl = loop.settings, loop.controller
        self.transfer = _transfer(start, walking_waist(start)[0], final, settings.reach_duration)
        self.waist_path = self.transfer  # the waist's: a plan from the stance keeps it
        self.watch = sensing.scenario.watched_in_reach  # else the final posture holds the gaze
        self._still = np.zeros(loop.simulator.robot.nv - 6)
        self.final = final  # the plan whose posture the reach goes to
        posture = self._posture(final)
        ctl.set_posture(posture)
        self.neck = (loop.t, posture, self._still)  # the posture's path (`_neck_path`)
        self.knee_bend = knee_bend
        ctl.keep_knees_bent(knee_bend, loop.q_ref, final.final_q)  # class 56
        ctl.limit_posture_speed(sensing.scenario.reach_posture_speed)  # class 83
        ctl.set_gaze_target(sensing.goal.gaze_point if self.watch else None)
        self.lead = Ramp(0.0, duration=ctl.activation.ramp.duration)  # the gaze's feedforward
        self.lead.set(1.0, loop.t)  # blends in: a step of it jolted the ZMP out at once
        ctl.regulate_momentum(False)  # the reach is slow (but see `tick`: a goal moved on)
        loop.stabilizer.release(loop.t, settings.reach_duration)  # it stabilizes the walk
        self.armed = False
        self.left = False  # the goal left the stance's reach: stand up and plan again
        self.planned_for = np.array(final.target, dtype=float)  # the posture's grasp point
        self.away = 0  # consecutive updates with the goal beyond `reach_follow`
        self.moved_on = False  # the goal went beyond it in a scenario whose hands follow
        self.balanced = False  # the momentum balanced again for hands that follow
        self.planned = final.target
        self.restep = restep
        self.asked_for = self.planned_for  # the goal of the latest plan from the stance
        self.pending: tuple[Plan | None, float, str, float] | None = None  # its plan, ms, why, t
        self.confirm = _confirmation(sensing, settings)
        self.aimed = np.array(final.target, dtype=float)  # the hand's latest target [m]
        self.rested = self.aimed  # the hand's target where it settled before a lift [m]
        self.rolls = sensing.scenario.target_rolls  # the armed hand glides to a new goal
        self.still = False  # every joint and base speed of the latest tick below stop_speed
        self.glide: Glide | None = None  # the hand target's glide under way

    def _posture(self, plan: Plan, point: np.ndarray | None = None) -> np.ndarray:
        """The posture reference (nq,): ``plan``'s final posture inside the joint limits, its
        neck turned to the gaze point ``point`` (None: the goal's) when the reach watches the
        target (`gaze_posture`, from the neck as it stands): the planner's neck looks down at
        the catch point, and the posture level, sharing that error with the torso under the
        gaze, held the torso leaned back (0.5 rad: the hands never entered)."""
        robot = self.loop.simulator.robot
        q = inside_limits(robot, plan.final_q, self.loop.settings.limit_margin)
        joints = neck_joints(robot) if self.watch else ()
        if not joints:
            return q
        neck = [robot.q_index(name) for name in joints]
        q[neck] = self.loop.q_ref[neck]
        with suppress(InvalidInput):  # behind the cameras: the neck as it stands
            point = self.sensing.goal.gaze_point if point is None else point
            q = gaze_posture(robot, point, q, joints=joints)
        return inside_limits(robot, q, self.loop.settings.limit_margin)

    def _neck_path(self, t: float) -> tuple[float, np.ndarray, np.ndarray]:
        """(``t``, the posture reference (nq,), its joints' rate (nv - 6,) [rad/s]): the neck
        turned to the gaze at ``t`` [s] (`Sensing.gaze`), moving to where the gaze is one
        perception period later; a posture whose neck waits at each update for the next
        pulled the torso off its posture under the leading gaze (the hands never entered)."""
        point, velocity = self.sensing.gaze(t)
        period = self.sensing.perception.estimator.period
        q = self._posture(self.final, point)
        ahead = self._posture(self.final, point + period * velocity)
        return t, q, (ahead[7:] - q[7:]) / period

    def _follow_neck(self, t: float) -> None:
        """Move the posture reference along `neck` to ``t`` [s]."""
        start, q, rate = self.neck
        q = q.copy()
        q[7:] += rate * (t - start)
        robot, margin = self.loop.simulator.robot, self.loop.settings.limit_margin
        self.loop.controller.move_posture(inside_limits(robot, q, margin), rate)

    def _aim(self, t: float, goal: np.ndarray, correction: np.ndarray = _NONE) -> None:
        """Aim the hand at ``t`` [s] at the goal point ``goal`` [m], moved within
        ``reach_bound`` of the plan's target, less ``correction`` (the measured palm's offset
        from the controller's) cut to ``reach_bound``: taken at every update, it integrates
        the measured palm's error, and a real palm that did not follow the controller's wound
        it up to 0.57 m (docs/reliability.md class 99); an armed hand of a rolling target
        glides there from its target over a perception period (`Glide`, `_glide`; class 92)."""
        bound = self.loop.settings.reach_bound
        target = within(goal, self.planned, bound) - shorter(correction, bound)
        if self.rolls and self.armed:
            period = self.sensing.perception.estimator.period
            self.glide = Glide(self.aimed, target, t, period)
            return
        self.aimed = target
        self.loop.controller.set_hand_target(target, orientation=self.sensing.scenario.orientation)

    def _glide(self, t: float) -> None:
        """Move the hand target along its glide to ``t`` [s], if one is under way."""
        if self.glide is None:
            return
        self.aimed = self.glide.at(t)
        self.loop.controller.set_hand_target(
            self.aimed, orientation=self.sensing.scenario.orientation
        )
        if self.glide.done(t):
            self.glide = None

    def held(self) -> Reference:
        """The reference the reach holds at its end (feet, CoM, waist)."""
        end = self.transfer.end_time
        return Reference(self.transfer.sample(end), waist=self.waist_path.waist(end))

    def tick(self, t: float) -> Verdict | None:
        """Perceive, re-aim the armed hand and track the transfer one period at ``t`` [s]; at
        the verdict, the controller's knees back to their limits and its posture to its gain."""
        verdict = self._tick(t)
        if verdict is not None:
            self.loop.controller.keep_knees_bent(None)
            self.loop.controller.limit_posture_speed(None)
        return verdict

    def _tick(self, t: float) -> Verdict | None:
        loop, ctl, scenario = self.loop, self.loop.controller, self.sensing.scenario
        sighting = self.sensing.update(t, loop.q_ref)
        goal = self.sensing.goal
        sample = self.transfer.sample(t)
        arrived = sample.t >= self.transfer.end_time
        if self.watch:  # led where the filter carries it, with its velocity (class 78)
            point, velocity = self.sensing.gaze(t)
            ctl.set_gaze_target(point, self.lead.value(t) * velocity)
            if sighting is not None and sighting.new_goal:
                self.neck = self._neck_path(t)
            self._follow_neck(t)
        if sighting is not None and sighting.new_goal:
            far = float(np.linalg.norm(goal.grasp_point - self.planned_for))
            self.away = self.away + 1 if far > loop.settings.reach_follow else 0
            self.moved_on = self.moved_on or (self.away > 0 and not scenario.stands_up_in_reach)
            if sighting.measured:
                self.confirm.sighted(goal.grasp_point)
        if sighting is not None and self.confirm.busy:
            self.confirm.frame(self.sensing.perception.frames(goal.position))
        self._confirming(t, goal)
        if self.moved_on and not self.balanced and ctl.activation.event is not None:
            # the hands follow it up to `reach_bound` from the posture's palms: not slow
            # (entering 0.1 m off, the arms ran at 1.7 rad/s and the momentum's rate put the
            # ZMP out): the momentum is balanced again, as in the walk, once the hands enter;
            # before, it held the posture off its target (mirroring the transfer: 0.21 rad)
            # and the hands never entered (docs/reliability.md class 22)
            ctl.regulate_momentum(True)
            self.balanced = True
        if self.restep is not None and not arrived:
            self._replan(t, goal.grasp_point)
        lost = self.sensing.lost  # not where it was estimated: search for it (`Approach`)
        if (
            arrived
            and (self.away >= 2 or lost)
            and scenario.stands_up_in_reach
            and self._may_leave()
        ):
            self.left = True
            return Verdict("")
        follows = self.away == 0 or not scenario.stands_up_in_reach  # a goal beyond: not chased
        lifted = self.confirm.busy  # the hand is the confirmation's
        if sighting is not None and self.armed and follows and not lifted:  # less what the
            # servos leave off
            self._aim(t, goal.grasp_point, self._offset(sighting.palm))
        if arrived and not self.armed:
            self._aim(t, goal.grasp_point)
            self.armed = True
        if not lifted:
            self._glide(t)
        sample = self.transfer.sample(t)  # turned by a plan from the stance, maybe
        reference = Reference(sample, self.waist_path.waist(sample.t), self.footprints)
        tick = loop.tick(reference)
        if tick.verdict is not None:
            return tick.verdict
        settings, out = loop.settings, tick.output
        self.still = float(np.max(np.abs(out.v))) < settings.stop_speed
        if (
            scenario.ends_when_settled
            and arrived
            and not self.sensing.moving  # a ball rolling from under the palm: not done
            and not self._chasing()  # nor one the hand has not caught up with (class 91)
            and ctl.activation.ramp.value(sample.t) == 1.0
            and out.errors["hand"] < settings.stop_error
            and self.still
            and not lifted
        ):
            covered_off = self.sensing.covered_off(goal.grasp_point)
            if self.confirm.may_end(self.sensing.unseen_for(t), covered_off):
                return Verdict("")
            self._lift(t, goal)
        return out_of_time(loop)

    def _chasing(self) -> bool:
        """Whether the hand has yet to aim at the latest goal, for a rolling target: its
        target still ``stop_error`` or more from it on its glide, or the goal beyond
        ``reach_follow`` of the posture's grasp point (`away`: not followed, and the next
        update decides whether it has left the reach). A hand settled on its target ended
        the reach while the ball rolled on, ideal perception having no filter to call it
        moving (docs/reliability.md class 91)."""
        if not self.rolls:
            return False
        glide, tolerance = self.glide, self.loop.settings.stop_error
        gliding = glide is not None and float(np.linalg.norm(glide.end - self.aimed)) >= tolerance
        return gliding or self.away > 0

    def _may_leave(self) -> bool:
        """Whether the reach may end with ``left`` now: at once, or, for a rolling target,
        once the robot is still (`StandPhase` takes the hand out of the stack at once, which
        is smooth only for a still arm: the hand still closing 3 cm on its last target at
        9 cm/s, its rows' removal put the ZMP 8.8 cm out at that tick; docs/reliability.md
        class 92). Meanwhile the hand settles on the last goal it followed."""
        return self.still or not self.rolls

    def _offset(self, palm: np.ndarray) -> np.ndarray:
        """(3,) [m] the measured palm's offset from ``palm``, the controller's (what the
        servos leave off)."""
        loop = self.loop
        return loop.recorder.palm(loop.simulator.q_measured(), self.sensing.scenario.hand) - palm

    def _confirming(self, t: float, goal: Goal) -> None:
        """One period of the confirmation's lift at ``t`` [s], if one is under way: back to
        ``goal`` once seen; having waited in vain, a lift elsewhere, or the target lost after
        the last (`Confirmation`)."""
        confirm, ctl = self.confirm, self.loop.controller
        if confirm.due_back(t):
            if confirm.again:  # seen nothing: from elsewhere (class 88)
                self._lift_elsewhere(t, goal)
            elif confirm.loses:  # nor from there: lost, searched for from the stance (`_tick`)
                self.sensing.forget(unseen=True)
            else:  # seen, or blind after a search: back where it had settled, as the goal moved
                bound = self.loop.settings.reach_bound
                moved = within(goal.grasp_point, self.planned, bound)
                settled = within(confirm.settled_on, self.planned, bound)
                confirm.back(t, moved - settled + self.rested)
        if confirm.home(t):  # the reach's momentum setting again, for its settle, ramped
            ctl.regulate_momentum(self.balanced, ramp=ctl.activation.ramp.duration)  # class 46
        hand = confirm.hand(t)
        if hand is not None:
            self.aimed = hand
            ctl.set_hand_target(hand, orientation=self.sensing.scenario.orientation)

    def _lift(self, t: float, goal: Goal) -> None:
        """Lift the hand from ``t`` [s] clear of ``goal``, the gaze on it, the run's time
        limit extended by the lift's bound (`Confirmation`), the momentum balanced while the
        arm moves (kept off, the default ball rolled 9 cm under the hand fell in the lift, at
        12.7 s, ZMP 7.2 cm out) and set back as the reach has it once the hand is back
        (`_confirming`: balanced on, it held the upper body off its posture, as in class 22,
        and the settle after the return took 5.2 s, past the lift's bound; switched off at
        once, the posture still moving, the ZMP jumped and two `test_look` runs fell: it ramps
        out over the controller's ``ramp``; docs/reliability.md class 46, session 13)."""
        sensing = self.sensing
        up = clear_of_sight(
            goal.position,
            goal.grasp_point,
            sensing.occluded,
            stance_heading(self.footprints),
            sensing.scenario.hand,
        )
        self.rested = self.aimed
        self.glide = None  # the lift moves the hand from where its target is
        self.confirm.lift(t, self.aimed, goal.grasp_point, up)
        self.loop.extra_time += self.confirm.bound
        ctl = self.loop.controller
        ctl.set_gaze_target(goal.gaze_point)
        ctl.regulate_momentum(True)

    def _lift_elsewhere(self, t: float, goal: Goal) -> None:
        """Move the lifted hand from ``t`` [s] to a point off the cameras' line of sight to
        ``goal`` (`off_line_of_sight`), the run's time limit extended by another lift's bound."""
        sensing = self.sensing
        body = np.mean([[foot.x, foot.y] for foot in self.footprints], axis=0)
        up = off_line_of_sight(
            goal.position, goal.grasp_point, sensing.occluded, sensing.perception.eye(), body
        )
        self.confirm.lift(t, self.aimed, self.confirm.settled_on, up)
        self.loop.extra_time += self.confirm.bound

    def _replan(self, t: float, goal: np.ndarray) -> None:
        """Plan from the stance when the goal (3,) [m] has moved beyond ``reach_follow`` of the
        posture's and of the latest plan's, and turn to a plan without a step once due."""
        assert self.restep is not None
        follow = self.loop.settings.reach_follow
        if self.pending is None:
            off = min(np.linalg.norm(goal - p) for p in (self.planned_for, self.asked_for))
            if off > follow:
                plan, ms, why = self.restep(self.final)
                self.pending, self.asked_for = (plan, ms, why, t), np.array(goal, dtype=float)
            return
        plan, ms, why, asked = self.pending
        if t < asked + ms / 1000.0 - 1e-9:
            return
        self.pending = None
        turned = plan is not None and plan.steps == 0
        steps = None if plan is None else plan.steps
        detail = "" if turned else why or f"{steps} steps: the hands follow"
        record = Replan(asked, ms, "goal moved in the reach", turned, steps, t, detail)
        event = (
            ReplanEvent(record, plan) if turned else ReplanEvent(replace(record, applied_at=None))
        )
        self.loop.record(event)
        if plan is None or not turned:
            return
        end = max(self.transfer.end_time, t + RETARGET)
        # the CoM from where it is, as it moves; the waist on its way (restarted at rest, its
        # rate stopped within a tick, the ZMP left the sole at once)
        waist = self.waist_path.waist(t)[0]
        self.transfer = _transfer(self.transfer.sample(t), waist, plan, end - t)
        self.loop.controller.keep_knees_bent(self.knee_bend, self.loop.q_ref, plan.final_q)
        self.final = plan
        self.loop.controller.set_posture(self._posture(plan))
        self.neck = self._neck_path(t) if self.watch else self.neck
        self.planned_for = self.planned = np.array(plan.target, dtype=float)
        self.away, self.moved_on = 0, False


def _confirmation(sensing: Sensing, settings: ControlSettings) -> Confirmation:
    """The reach's confirmation (`Confirmation`): needed for a target that may move unseen
    (`Scenario.searched_when_lost`), reached by one hand that hides it from the perception, in
    a scenario that ends once settled; the tracker's gap is ``lost_after`` updates; its lifts
    that see nothing take the target as lost once in a run (`Sensing.lost_unseen`)."""
    scenario = sensing.scenario
    hides = scenario.hand_hides_target and sensing.perception.name != "ideal"
    one_hand = scenario.hand in SIDES
    needed = hides and one_hand and scenario.searched_when_lost and scenario.ends_when_settled
    return Confirmation(
        needed=needed,
        gap=sensing.lost_after * sensing.perception.estimator.period,
        tolerance=scenario.tolerance,
        lifts=settings.confirm_lifts,
        wait=settings.confirm_wait,
        move=settings.confirm_move,
        searches=not sensing.lost_unseen,  # once in a run (class 88)
    )


def _transfer(start: WalkSample, waist: np.ndarray, plan: Plan, duration: float) -> ReachTransfer:
    """The transfer from ``start`` (the waist at ``waist`` (3, 3)) to ``plan``'s final CoM and
    waist over ``duration`` [s]."""
    R_final = np.asarray(pin.Quaternion(plan.final_q[3:7]).toRotationMatrix())
    return ReachTransfer(start, waist_start=waist, com=plan.com, waist=R_final, duration=duration)


def inside_limits(robot: Robot, q: np.ndarray, margin: float) -> np.ndarray:
    """``q`` with its joint angles at least ``margin`` [rad] inside the joint limits."""
    out = np.array(q, dtype=float)
    out[7:] = np.clip(out[7:], robot.lower_limits + margin, robot.upper_limits - margin)
    return out


def shorter(offset: np.ndarray, length: float) -> np.ndarray:
    """``offset`` (3,) [m] cut to ``length`` [m] along its direction (itself if not longer)."""
    norm = float(np.linalg.norm(offset))
    return offset * (length / norm) if norm > length else offset


def within(point: np.ndarray, centre: np.ndarray, radius: float) -> np.ndarray:
    """``point`` (3,) [m] with its horizontal offset from ``centre`` cut to ``radius`` [m]."""
    out = np.array(point, dtype=float)
    offset = out[:2] - centre[:2]
    norm = float(np.hypot(*offset))
    if norm > radius:
        out[:2] = centre[:2] + offset * (radius / norm)
    return out
