"""The approach: walk to the goal (`WalkPhase`) and reach it (`ReachPhase`), and again from the
stance whenever the goal leaves the stance's reach during the reach.

When the reach ends with ``left`` (the object moved beyond ``reach_follow`` of the grasp point
its final posture was planned for), or the walk ends on a stance its plan's final posture does
not stand on (its soles more than ``stance_tolerance`` off the feet: the last landings' drift
was never replanned, as a replan due after the walk's end is dropped; the reach then bent the
legs toward a posture for other feet, and the robot fell), the robot stands up (`StandPhase`),
plans afresh from its
stance for the latest goal (`FootstepPlanner.plan` from the controller's configuration: the
plan may have no step, a new posture only), holds the standing posture for the plan's compute
time (in simulated time, as a replan during the walk), then walks it and reaches again; an
obstacle a sole already stands on is shrunk clear of it for that plan, or left out
(`off_stance`). A goal
that no plan from the stance reaches ends the run. A scenario without
`Scenario.stands_up_in_reach` (the balloon: down before a stand-up is over) plans from the
stance at the walk's end also when the goal has moved beyond ``reach_follow`` of the plan's
(the balloon drifting on), never from the reach; a scenario whose object may roll away
(`Scenario.searched_when_lost`) does so when it rolled beyond ``reach_follow`` after the walk's
last landing (the walk no longer replans for it: `WalkPhase.stance_kept`).

A target lost (`Sensing.lost`: not where it is estimated) at the walk's end or once the reach's
CoM has arrived is searched for again: the robot stands up as above, looks and searches for it
from the stance as at the start (`LookPhase`: the gaze, then turning in place), settles, and
plans from the stance for where it is seen (docs/reliability.md, class 25); not found after
the whole search ends the run.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import replace

import numpy as np

from locoman.geometry import Footstep
from locoman.planning import FootstepPlanner, Plan, Replanner
from locoman.planning.entry import sole_poses
from locoman.robots import SIDES
from locoman.scenarios.catchable import Walker
from locoman.scenarios.disturbances import StepDrift
from locoman.scenarios.loop import ControlLoop, Reference
from locoman.scenarios.online import ComputeTimes
from locoman.scenarios.phases.look import LookPhase
from locoman.scenarios.phases.reach import ReachPhase
from locoman.scenarios.phases.stand import StandPhase
from locoman.scenarios.phases.walk import WalkPhase
from locoman.scenarios.result import Replan, ReplanEvent
from locoman.scenarios.search_pattern import SearchPattern
from locoman.scenarios.sensing import Sensing
from locoman.scenarios.settings import RunSettings
from locoman.scenarios.verdict import Verdict
from locoman.tasks import Obstacle
from locoman.tasks.stance_obstacles import clear_of_stance
from locoman.walking import PatternGenerator, WalkSample

MOVED_OFF = "goal moved off the plan"
"""Why a walk's end plans from the stance when the goal moved on (`Approach.replan_at_walk_end`):
the one case whose plan is walked only in time (`Approach.too_late`); a stance off the final
posture is planned again whatever the time (the reach would bend the legs toward other feet)."""


class Approach:
    """Walk ``plan`` and reach, on ``loop``, again from the stance as needed (see the module).

    Args:
        loop: the run's control loop.
        sensing: the target's estimate and the latest goal.
        planner: the planner of ``plan`` (it plans from the stance).
        plan: the initial plan.
        settings: the run's settings.
        strategy: the replanning strategy (`Replanner`).
        drift: the landing errors of the steps (`StepDrift`).
        standing: (nq,) the standing configuration (the posture of a stand-up).
        generator: the look's pattern generator to walk the initial plan on (`WalkPhase`);
            None: a new one.
        search: the search for a lost target (the start's: `Scenario.search_floor`).
    """

    def __init__(
        self,
        loop: ControlLoop,
        sensing: Sensing,
        planner: FootstepPlanner,
        plan: Plan,
        *,
        settings: RunSettings,
        strategy: str,
        drift: StepDrift,
        standing: np.ndarray,
        generator: PatternGenerator | None = None,
        search: SearchPattern | None = None,
    ):
        self.loop = loop
        self.sensing = sensing
        self.planner = planner
        self.settings = settings
        self.strategy = strategy
        self.drift = drift
        self.standing = standing
        self.search = search
        self.times = ComputeTimes(settings.replanning.compute_ms)  # those after the initial
        self.phase: WalkPhase | ReachPhase | StandPhase | LookPhase = self._walk(plan, generator)
        self.reach: ReachPhase | None = None  # the reach under way, if any
        self.planned: Plan | None = None  # a plan from the stance, while its time passes
        self.ended: Plan | None = None  # the plan of a walk that ended off its goal
        self.reach_on = False  # its plan from the stance came too late: reach on ``ended``

    def tick(self, t: float) -> Verdict | None:
        """One period of the current phase at ``t`` [s], or the move to the next one."""
        phase = self.phase
        verdict = phase.tick(t)
        if verdict is None or verdict.reason:
            return verdict
        loop, sensing = self.loop, self.sensing
        if isinstance(phase, WalkPhase):
            generator = phase.generator
            why = self.replan_at_walk_end(phase.plan)
            if why:
                self.ended = phase.plan if why == MOVED_OFF else None  # its stance holds
                held = Reference(phase.sample(), footprints=generator.footprints)
                settle = generator.timing.double_support  # the walk ends standing
                self.phase = StandPhase(  # the upper body stays as it walked
                    loop, sensing, held, None, reason=why, restart=False, duration=settle
                )
                return None
            self.reach = self._reach(phase.plan, phase.sample(), generator.footprints)
            self.phase = self.reach
        elif isinstance(phase, ReachPhase):
            if not phase.left:
                return verdict
            held = phase.held()
            why = "target lost" if sensing.lost else "goal left the reach"
            self.phase = StandPhase(
                loop,
                sensing,
                held,
                self.standing,
                reason=why,
                restart=True,
                duration=loop.settings.reach_duration,
            )
            self.reach = None
        elif isinstance(phase, LookPhase):  # seen again: settle, then plan from the stance
            settle = phase.generator.timing.double_support
            self.phase = StandPhase(
                loop,
                sensing,
                phase.reference(),
                None,
                reason="target searched for again",
                restart=False,
                duration=settle,
            )
        elif sensing.lost:  # stood up with the target lost: search for it from the stance
            self.phase, self.planned, self.reach_on = self._look(phase), None, False
        elif self.reach_on:  # the walk's plan, reached from the stance it stood on
            assert self.ended is not None
            end = phase.transfer.sample(phase.transfer.end_time)
            self.reach = self._reach(self.ended, replace(end, t=t), phase.footprints)
            self.phase, self.reach_on, self.ended = self.reach, False, None
        elif self.planned is None:  # stood up: plan from the stance, then hold for its time
            plan, ms = self.from_stance(t)
            due = t + ms / 1000.0
            late = self.too_late(plan.steps, due) if plan.reached and self.ended else ""
            walked = plan.reached and not late
            reason, detail = phase.reason, late or ("" if plan.reached else plan.reason)
            record = Replan(
                t,
                ms,
                reason,
                accepted=walked,
                steps=plan.steps if plan.reached else None,
                applied_at=due if walked else None,
                detail=detail,
            )
            loop.record(ReplanEvent(record, plan if walked else None))
            if not plan.reached:
                return Verdict(f"no plan from the stance at t = {t:.2f} s: {plan.reason}")
            self.planned = plan if walked else None
            self.reach_on = late != ""
            phase.hold_until = due
        else:
            sensing.trigger.reset(t, self.planned.target)
            self.phase, self.planned = self._walk(self.planned), None
        return None

    def replan_at_walk_end(self, plan: Plan) -> str:
        """Why the walk of ``plan`` that just ended is planned again from the stance before
        the reach ("": it is not): its stance is off the final posture's, or, in a scenario
        that does not stand up in the reach, the goal moved beyond ``reach_follow`` of the
        plan's (the balloon drifting on: after the walk its hands could follow it only
        within ``reach_bound``) or the object rolled that far after the walk's last landing
        (`WalkPhase.stance_kept`: a plan from the stance may add steps; class 89)."""
        scenario, settings = self.sensing.scenario, self.loop.settings
        if self.sensing.lost:
            return "target lost"
        if not scenario.plans_from_stance:
            return ""
        if self.stance_error(plan) > settings.stance_tolerance:
            return "stance off the final posture"
        moved = float(np.linalg.norm(self.sensing.goal.grasp_point - plan.target))
        if moved <= settings.reach_follow:
            return ""
        if not scenario.stands_up_in_reach:
            # no step in time: the reach plans its posture again from the stance (`restep`)
            return "" if self.too_late(1, self.loop.t) else MOVED_OFF
        # a roll after the walk's last landing, left to this plan (`WalkPhase.stance_kept`)
        return MOVED_OFF if scenario.searched_when_lost else ""

    def from_stance(self, t: float) -> tuple[Plan, float]:
        """A plan from the controller's configuration for the latest goal at ``t`` [s], and
        the compute time [ms] it counts (`ComputeTimes`)."""
        del t  # planned now; the caller holds for its time
        goal, scenario = self.sensing.goal, self.sensing.scenario
        plan = self.planner.plan(
            goal.grasp_point,
            hand=scenario.hand,
            orientation=scenario.orientation,
            obstacles=self.off_stance(goal.ground),
            q_start=self.loop.q_ref,
            grasp_stance=scenario.grasp_stance,
        )
        return plan, self.times.count(plan.timing_ms)

    def repose(self, plan: Plan) -> tuple[Plan | None, float, str]:
        """A plan from the stance for the latest goal warm-started at ``plan``'s (`Replanner`,
        ``plan`` rooted at the feet): the new plan (None: failed), the compute time [ms] it
        counts and why it failed. (A plan from the stance from scratch turned the arms 2.2 rad
        off the reach's posture, and the robot fell.)"""
        goal = self.sensing.goal
        replanner = Replanner(self.planner, plan)
        replanner.set_target(goal.grasp_point, obstacles=self.off_stance(goal.ground))
        result = replanner.replan()
        ms = self.times.count(result.ms)
        return (result.plan if result.accepted else None), ms, result.reason

    def too_late(self, steps: int, due: float) -> str:
        """Why a walk of ``steps`` from the stance, from ``due`` [s] on, gets the palms up only
        after the target is predicted where they meet it (`Predictor.arrival`: the balloon
        down to them), or ``""``: its steps (the profile's timing from a stand: `Walker`), the
        final double support and the reach's transfer. A walk that late is a miss standing at
        best; the reach on the walk's plan follows the goal within ``reach_bound``
        (docs/reliability.md class 38)."""
        predictor = self.sensing.predictor
        arrival = None if predictor is None else predictor.arrival()
        if arrival is None or steps == 0:
            return ""
        walker = Walker.of(self.loop.simulator.robot, 0.0, self.settings)
        up = due + walker.before + steps * walker.period + walker.after
        if up <= arrival:
            return ""
        return f"too late: the palms up at {up:.2f} s, the target there at {arrival:.2f} s"

    def stance_error(self, plan: Plan) -> float:
        """How far [m, rad] the soles of ``plan``'s final posture are from the feet of the
        controller's configuration: the largest of their distances and heading differences."""
        recorder, q = self.loop.recorder, self.loop.q_ref
        worst = 0.0
        for side in SIDES:
            a, b = recorder.sole_pose(plan.final_q, side), recorder.sole_pose(q, side)
            turn = abs(math.remainder(a.yaw - b.yaw, math.tau))
            worst = max(worst, math.hypot(a.x - b.x, a.y - b.y), turn)
        return worst

    def off_stance(self, obstacles: Sequence[Obstacle]) -> list[Obstacle]:
        """``obstacles`` clear of the soles of the controller's configuration: the stance
        cannot keep off them (the ball's disc under a drifted foot), and the planner refuses a
        start on an obstacle; a disc shrinks until they stand clear of it, the plan's steps
        keeping off the rest (`clear_of_stance`), another obstacle is left out."""
        feet = sole_poses(self.loop.simulator.robot, self.loop.q_ref).values()
        planner = self.planner
        return clear_of_stance(obstacles, feet, planner.sole, planner.obstacle_margin)

    def _reach(self, plan: Plan, start: WalkSample, footprints: Sequence[Footstep]) -> ReachPhase:
        """The reach of ``plan`` from the walk's sample ``start`` on ``footprints``; in a
        scenario whose hands follow the goal, planning its posture again from the stance."""
        follows = not self.sensing.scenario.stands_up_in_reach
        restep = self.repose if follows else None
        bend = self.settings.planner.knee_bend
        return ReachPhase(self.loop, self.sensing, plan, start, footprints, restep, bend)

    def _look(self, stand: StandPhase) -> LookPhase:
        """A look and search from the stance ``stand`` stood up on (`LookPhase`), the momentum
        regulated as in a walk (it may turn in place)."""
        end = stand.transfer.sample(stand.transfer.end_time)
        a, b = end.left, end.right
        left = Footstep("left", float(a.position[0]), float(a.position[1]), float(a.yaw))
        right = Footstep("right", float(b.position[0]), float(b.position[1]), float(b.yaw))
        control, loop = self.settings.control, self.loop
        generator = PatternGenerator(left, right, zc=control.zc, timing=control.timing, dt=loop.dt)
        loop.controller.regulate_momentum(True)
        return LookPhase(
            loop, self.sensing, generator, self.search, self.settings.planner.step_margin
        )

    def _walk(self, plan: Plan, generator: PatternGenerator | None = None) -> WalkPhase:
        replanner = Replanner(self.planner, plan, strategy=self.strategy, locked=min(1, plan.steps))
        return WalkPhase(
            self.loop,
            self.sensing,
            replanner,
            settings=self.settings,
            drift=self.drift,
            generator=generator,
            times=self.times,
        )
