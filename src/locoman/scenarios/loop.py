"""The control loop of a run: one `ControlLoop.tick` per control period, whatever the phase.

A tick tracks a `Reference` (the pattern generator's sample, a CoM transfer's, ...): the
`WalkingStabilizer` corrects it when the simulator measures foot forces and the robot's state
(MuJoCo), the controller tracks it and integrates its own configuration (``q_ref``: the stack
of tasks runs on it, as on HRP-2), the simulator's servos follow, the `Recorder` takes the
sample, the reference's pattern generator (if any) moves on and a step that landed is recorded
where the simulated sole is; then the watches (`Phase`s judged after every period, e.g. the
balloon's) and the observers (a video, a progress bar: `Observer`) see the `Tick`, with the
(re)plannings the phase recorded since the previous period (`ControlLoop.record`:
`ReplanEvent`s, each with the plan the pattern generator got).

The phases of a run (`locoman.scenarios.phases`) decide the reference and when they are done;
``loop.run(phase)`` ticks a phase until its `Verdict`; from outside (a viewer), call
``phase.tick(loop.t)`` once per frame instead. `AfterGrasp` is what a scenario's phase after
the grasp starts from (`Scenario.after_grasp`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from locoman.control.controller import ControlStep, WholeBodyController
from locoman.control.walking_stabilizer import MeasuredRobot, WalkingStabilizer
from locoman.planning import Footstep
from locoman.scenarios.recorder import Recorder
from locoman.scenarios.result import Replan, ReplanEvent
from locoman.scenarios.settings import ControlSettings
from locoman.scenarios.verdict import Verdict
from locoman.sim.monitor import SimStatus
from locoman.sim.protocol import Simulator
from locoman.walking import PatternGenerator, WalkSample


@dataclass(frozen=True)
class Reference:
    """What one control period tracks.

    Attributes:
        sample: the feet and CoM reference (its ``t`` is the loop's time) [m, s].
        waist: the waist's world orientation (3, 3) and angular velocity (3,) [rad/s]; None:
            upright with the feet's mean heading.
        footprints: the footprints being walked, for the observers (e.g. drawn in a video).
        generator: the pattern generator ``sample`` comes from: it moves on after the period
            and its landings are recorded; None for a reference of its own (a transfer).
        commanded: the target each of the generator's steps was commanded to, by its index,
            before its landing error (`OnlinePlan`); None: the generator's own steps.
    """

    sample: WalkSample
    waist: tuple[np.ndarray, np.ndarray] | None = None
    footprints: Sequence[Footstep] = ()
    generator: PatternGenerator | None = None
    commanded: Mapping[int, Footstep] | None = None


@dataclass(frozen=True)
class Landing:
    """A step of the reference's pattern generator landed in the period.

    Attributes:
        index: the generator's index of the step.
        side: ``left`` or ``right``.
        held: where the controller holds that sole (its configuration's sole pose: the
            pattern's footprint, landing drift included).
        measured: where the simulated sole is.
    """

    index: int
    side: str
    held: Footstep
    measured: Footstep


@dataclass(frozen=True)
class Tick:
    """One control period, as the observers and the phases see it.

    Attributes:
        t: time of the reference tracked [s]; the loop's clock is one period later.
        reference: what was tracked (before the stabilizer's correction).
        output: the controller's step (``q_des``, ``v``, task errors).
        status: the simulator's status after the period (``fallen``, ...).
        landing: the step that landed in the period, if any.
        verdict: why the run ends here (a fall, a watch's verdict), else None.
        simulator: the simulated world.
        replans: the (re)plannings recorded since the previous period, in order.
    """

    t: float
    reference: Reference
    output: ControlStep
    status: SimStatus
    landing: Landing | None
    verdict: Verdict | None
    simulator: Simulator = field(repr=False)
    replans: tuple[ReplanEvent, ...] = ()


class Observer(Protocol):
    """Sees every control period of a run (a video recorder, a progress bar)."""

    def on_tick(self, tick: Tick) -> None:
        """Called after each period, with its `Tick`."""


class ControlLoop:
    """Owns the controller, the stabilizer, the simulator, the recorder and the observers of
    a run; `tick` runs one control period (see the module).

    Args:
        simulator: the world, reset to the run's start.
        controller: the whole-body controller; its configuration ``q_ref`` starts at the
            simulator's measured one.
        settings: the control settings (walking height for the stabilizer, whether to
            stabilize).
        recorder: the run's trace.
        observers: called after every period (`Observer`).
    """

    def __init__(
        self,
        simulator: Simulator,
        controller: WholeBodyController,
        *,
        settings: ControlSettings,
        recorder: Recorder,
        observers: Sequence[Observer] = (),
    ):
        self.simulator = simulator
        self.controller = controller
        self.settings = settings
        self.recorder = recorder
        self.observers = list(observers)
        self.watches: list[Phase] = []  # judged after every period (they run no period)
        self.dt = simulator.params.control_period
        self.q_ref = simulator.q_measured()  # the controller integrates its own configuration
        self.measured = (
            simulator if settings.stabilize and isinstance(simulator, MeasuredRobot) else None
        )
        self.stabilizer = self._new_stabilizer()
        self.footsteps: list[Footstep] = []  # where the simulated soles landed, step by step
        self.commanded: list[Footstep] = []  # the targets those steps were commanded to
        self.held: list[Footstep] = []  # where the controller held those soles at the landing
        self.replans: list[Replan] = []  # every (re)planning of the run, in order
        self._unseen: list[ReplanEvent] = []  # recorded since the last period
        self.periods = 0
        self.extra_time = 0.0  # [s] the run may take beyond ``settings.max_time`` (`out_of_time`)

    @property
    def t(self) -> float:
        """The loop's clock: the time of the next period's reference [s]."""
        return self.periods * self.dt

    def record(self, event: ReplanEvent) -> None:
        """Record a (re)planning: into ``replans``, and for the observers at the next tick."""
        self.replans.append(event.replan)
        self._unseen.append(event)

    def restart_stabilizer(self) -> None:
        """A fresh stabilizer (its filters at rest, not released): a walk after the reach."""
        self.stabilizer = self._new_stabilizer()

    def tick(self, reference: Reference) -> Tick:
        """Track ``reference`` for one control period (see the module)."""
        sim, ctl = self.simulator, self.controller
        t = self.t
        sample = reference.sample
        if self.measured is not None:
            sample = self.stabilizer.correct(sample, self.measured)
        q = sim.q_measured()
        ctl.track(sample, waist=reference.waist)
        out = ctl.step(self.q_ref)
        self.q_ref = out.q_des
        status = sim.step(self.q_ref, qd_des=out.v)
        self.recorder.add(
            q,
            sample,
            sim,
            hand_error=out.errors["hand"],
            posture_error=out.errors["posture"],
            hand_active=out.hand_active,
        )
        self.periods += 1
        landing = self._advance(reference)
        verdict = None
        for watch in self.watches:  # every watch sees every period (it may move the scene)
            judged = watch.tick(self.t)
            verdict = judged if verdict is None else verdict
        if status.fallen:
            reason = f"the robot fell at t = {status.fall_time:.2f} s: {status.fall_reason}"
            verdict = Verdict(reason)
        tick = Tick(t, reference, out, status, landing, verdict, sim, tuple(self._unseen))
        self._unseen.clear()
        for observer in self.observers:
            observer.on_tick(tick)
        return tick

    def run(self, phase: Phase) -> Verdict:
        """Tick ``phase`` until its verdict."""
        while (verdict := phase.tick(self.t)) is None:
            pass
        return verdict

    def _advance(self, reference: Reference) -> Landing | None:
        """Move the reference's pattern generator on one period; the step that landed, if one
        did."""
        generator = reference.generator
        if generator is None:
            return None
        in_flight = generator.step_in_flight
        generator.tick()  # after the walk, only its clock moves on
        if in_flight is None or generator.step_in_flight == in_flight:
            return None
        side = generator.plan[in_flight].side
        measured = self.recorder.sole_pose(self.simulator.q_measured(), side)
        self.footsteps.append(measured)
        commanded = reference.commanded or {}
        self.commanded.append(commanded.get(in_flight, generator.plan[in_flight]))
        held = self.recorder.sole_pose(self.q_ref, side)
        self.held.append(held)
        return Landing(in_flight, side, held, measured)

    def _new_stabilizer(self) -> WalkingStabilizer:
        robot = self.simulator.robot
        return WalkingStabilizer(robot, zc=self.settings.zc, dt=self.dt)


class Phase(Protocol):
    """A stage of a run on a `ControlLoop` (walk, reach, pull, ...)."""

    def tick(self, t: float) -> Verdict | None:
        """At the loop's time ``t`` [s]: at most one `ControlLoop.tick`; a `Verdict` ends the
        phase (reason "" when done as planned; one given before the period leaves the period
        to the next phase), None goes on."""


@dataclass(frozen=True)
class AfterGrasp:
    """The run when the hand has closed on the target (or failed to): what a scenario's phase
    after the grasp starts from (`Scenario.after_grasp`).

    Attributes:
        loop: the run's control loop, the hand task in the stack at the grasp point.
        held: the reach's reference at its end (the feet, the CoM and the waist it holds).
        grasped: whether the simulator's grasp engaged (the phase judges a run without it).
        step_margin: (distance [m], angle [rad]) the run's planner shrinks the step limits by
            (`PlannerSettings.step_margin`): steps taken after the grasp keep it too.
    """

    loop: ControlLoop
    held: Reference
    grasped: bool = True
    step_margin: tuple[float, float] = (0.0, 0.0)
