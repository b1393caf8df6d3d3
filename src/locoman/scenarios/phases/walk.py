"""The walk: the pattern generator walks the plan while the replanner follows the feet and the
target (`OnlinePlan`), except, for an object that may roll away, once the plan has no step left
(`WalkPhase.stance_kept`: the walk's end plans from the stance for it, `Approach`).

The pattern generator's feet and CoM drive the controller, the waist upright, the upper body
held as it stands, the gaze on the latest goal's gaze point (`Goal`). Each landing re-roots the
replanner at the sole's pose in the controller's configuration and asks for a replan; the
`ReplanTrigger` asks for one when the goal's grasp point has moved enough; a new plan reaches
the pattern generator once its compute time has passed in simulated time. The phase is done
when the generator has walked every step (before that period: the reach takes it), or at a
fall, a watch's verdict or the time limit. A walk may start later than the run (after a reach
whose goal left, `StandPhase`): its generator's clock starts at 0, its samples are shifted to
the loop's time. Its first step is commanded within the step limits from the plan's support
footprint, every later one from the landed sole, both as the controller holds them (the step's
frame: `locoman.scenarios.online`).
"""

from __future__ import annotations

from dataclasses import replace

from locoman.planning import Plan, Replanner
from locoman.scenarios.disturbances import StepDrift
from locoman.scenarios.loop import ControlLoop, Reference
from locoman.scenarios.online import ComputeTimes, OnlinePlan
from locoman.scenarios.phases.base import out_of_time
from locoman.scenarios.sensing import Sensing
from locoman.scenarios.settings import RunSettings
from locoman.scenarios.verdict import Verdict
from locoman.walking import PatternGenerator, WalkSample


class WalkPhase:
    """Walk ``replanner``'s plan on ``loop``, replanning online (see the module).

    Args:
        loop: the run's control loop (its controller's configuration where the walk starts).
        sensing: the target's estimate and the latest goal (it has one).
        replanner: the warm planning state of the initial plan.
        settings: the run's settings (walking height, timing, replan budget).
        drift: the landing errors of the steps (`StepDrift`).
        generator: the look's pattern generator, standing where the plan starts, to walk on
            (its clock is the loop's: `LookPhase`); None: a new one at the plan's first two
            footprints (the loop at its start).
        times: the compute time each replan counts (`ComputeTimes`; None: the measured one).
    """

    def __init__(
        self,
        loop: ControlLoop,
        sensing: Sensing,
        replanner: Replanner,
        *,
        settings: RunSettings,
        drift: StepDrift,
        generator: PatternGenerator | None = None,
        times: ComputeTimes | None = None,
    ):
        self.loop = loop
        self.sensing = sensing
        plan = replanner.plan
        walked = 0 if generator is None else len(generator.plan)
        if generator is None:
            feet = {f.side: f for f in plan.footsteps[:2]}
            generator = PatternGenerator(
                feet["left"],
                feet["right"],
                zc=settings.control.zc,
                steps=plan.footsteps[2:],
                timing=settings.control.timing,
                dt=loop.dt,
            )
        else:
            generator.append_steps(plan.footsteps[2:])
        self.generator = generator
        self.online = OnlinePlan(
            replanner,
            self.generator,
            drift=drift,
            budget_ms=settings.replanning.budget_ms,
            slowdown=settings.replanning.slowdown,
            record=loop.record,
            walked=walked,
            times=times,
        )
        self.done = False  # every step walked: the reach follows
        self.t0 = loop.t - generator.time  # the loop's time at the generator's 0 [s]
        loop.controller.set_posture(loop.q_ref)  # walk with the upper body as it stands
        loop.controller.set_gaze_target(sensing.goal.gaze_point)
        loop.controller.regulate_momentum(True)  # off in a stand-up before this walk

    @property
    def plan(self) -> Plan:
        """The plan walked (the latest one the generator got, re-rooted at every landing)."""
        return self.online.plan

    @property
    def stance_kept(self) -> bool:
        """Whether a moved target is left to the walk's end (`Approach.replan_at_walk_end`):
        the plan has no step left and the object may roll away (`Scenario.searched_when_lost`).
        A replan then moves the final posture alone, warm-started on the stance: it leaned the
        body after a ball rolling out of the stance's reach (0.6 m from the CoM) rather than
        add a step, and the reach fell in its transfer (docs/reliability.md, class 89)."""
        return self.online.plan.steps == 0 and self.sensing.scenario.searched_when_lost

    def sample(self) -> WalkSample:
        """The generator's current sample, at the loop's time."""
        sample = self.generator.sample()
        return replace(sample, t=sample.t + self.t0)

    def tick(self, t: float) -> Verdict | None:
        """Perceive, replan when asked and due, and walk one period at ``t`` [s]."""
        loop, online, generator = self.loop, self.online, self.generator
        sighting = self.sensing.update(t, loop.q_ref)
        if sighting is not None and sighting.new_goal:
            goal = self.sensing.goal
            loop.controller.set_gaze_target(goal.gaze_point)
            if sighting.moved and not self.stance_kept:
                online.set_target(goal.grasp_point, obstacles=goal.ground)
        online.tick(t)
        if generator.finished:
            self.done = True
            return Verdict("")
        reference = Reference(
            self.sample(),
            footprints=generator.footprints,
            generator=generator,
            commanded=online.commanded,
        )
        tick = loop.tick(reference)
        landing = tick.landing
        if landing is not None:
            held = landing.held  # the controller's sole: the next step's frame
            online.on_landed(loop.t, landing.index, landing.side, (held.x, held.y, held.yaw))
        return tick.verdict or out_of_time(loop)
