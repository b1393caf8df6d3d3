"""Replanning in the loop: the replanner's plans reach the pattern generator in simulated time.

The replanner (`Replanner`) runs synchronously, but a plan it makes reaches the pattern
generator only once its measured compute time, times the planner slowdown factor (``slowdown``:
a machine that many times slower), has passed in simulated time (a wall-time budget is divided
by the factor, so that it holds on the slower machine): the result waits
in a queue with its due time, the generator walking the previous plan meanwhile (the planner is
busy: requests made then wait for the next replan). The footprint the next (or the current)
swing heads to is locked in every replan, and so is every later footprint whose step lifts off
before the plan is expected (`AHEAD` times the last delay of a replan of its kind, one that
tries fewer steps or one that does not; it tries them only if a pair stays free of that
longer lock; not with ``stop-and-go``, whose walk waits): a plan planned from where the walk
will be when it arrives. A plan stays
valid as long as no step it was free to move has lifted off before it is due; a plan that is
late in that sense, or due after the walk has ended, is dropped, and so is a failed one: the
previous plan goes on. (Locking the next footprint alone, a planner slower than a stepping
period was never heard: at 10 times the compute time every replan of the wall and the ball
came late, and the walk went on the initial plan to the old target.) Every replan is
recorded (`Replan`): when it was asked for and why, its compute time, whether the generator
got it, when, and its steps. `ComputeTimes` can replace the measured times with a run's
recorded ones: the same run then replays the same, whatever the machine's load.

Landings re-root the replanner at the landed sole pose (`Replanner.on_step_landed`), in the
state of the queued plan and in that of the executing one alike, so that dropping a queued plan
returns to the executing one with every landing applied. Only steps not yet started change in
the generator (`PatternGenerator.replace_steps` from `PatternGenerator.first_modifiable`).

Each step is *commanded* when the step before it lands (the first one at the start, from the
plan's support footprint): its target is the executing plan's next footprint, re-rooted at the
landed sole as the controller holds it, moved into the step limits from that sole and off the
ground obstacles
(`guarded_step`: a plan's own steps are inside and clear already; the guard covers steps in
place, plans made before a landing, and a plan moved with the landings' errors while replans
are refused, docs/reliability.md class 20), and the step's landing error (`StepDrift`) is
added to it in the generator. A plan applied before its first step lifts off re-commands that
step (with the same landing error).
`commanded` keeps every step's commanded target: the run's ``footsteps_commanded``. The held
sole, not the measured one, is the step's frame: the swing foot is carried from the stance foot
through the joints the controller commands, so in MuJoCo the step between two landed soles is
the step between the held ones (2 mm apart at the median over the 634 steps of a 40-run MuJoCo
wall sweep, where a sole measured off its held pose moved the step's target in the world by
8 mm at the median), also after a stance sole slid or spun (docs/reliability.md, class 85).

A ``frozen`` replan adds steps only while a target change has not reached the generator: the
replans of the landings alone (the drift) keep the plan's steps or fail, and the reach takes up
what they leave. (Before: at 10 times a 100 ms replan, plans dropped as late alternated with
retries that added steps, and the walk went on without end; docs/reliability.md, class 9.)
"""

from __future__ import annotations

import copy
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from typing import cast

import numpy as np

from locoman.planning import Footstep, Plan, Replanner
from locoman.planning.replanner import STEP_PERIOD, ReplanResult
from locoman.scenarios.disturbances import StepDrift, moved
from locoman.scenarios.result import Replan, ReplanEvent
from locoman.tasks import Obstacle
from locoman.tasks.step_guard import guarded_step
from locoman.walking import PatternGenerator

AHEAD = 1.5
"""A replan locks the footprints whose steps lift off within this times the last delay of a replan
of its kind (simulated time): a margin for a compute time that varies."""


class ComputeTimes:
    """The compute times [ms] that a run's replans count, in the order they are made: the
    measured ones, or ``recorded`` ones while they last (`ReplanSettings.compute_ms`: a
    recorded run replays with its timing, so a run that failed under load fails again)."""

    def __init__(self, recorded: Sequence[float] = ()):
        self.recorded = tuple(recorded)
        self.made = 0  # replans counted so far

    def count(self, measured: float) -> float:
        """The time [ms] the next replan counts, ``measured`` [ms] once the record is out."""
        k, self.made = self.made, self.made + 1
        return self.recorded[k] if k < len(self.recorded) else measured


@dataclass
class _Queued:
    """A plan waiting for its due time [s], with the executing state to fall back on."""

    t: float
    reason: str
    result: ReplanResult
    due: float
    landed: int  # steps of the plans landed when it was computed
    locked: int  # footprints it kept from the previous plan, from the generator's next step
    fallback: Replanner = field(repr=False)
    targets: int = 0  # target changes it was planned for (`OnlinePlan.set_target` calls)
    in_place: int = 0  # steps in place made while it was late (`stop-and-go`)


class OnlinePlan:
    """Keeps ``generator`` on the latest plan of ``replanner``.

    With the ``stop-and-go`` strategy, a landing after which the next step would lift off
    before the queued plan is due inserts a pair of steps in place (each foot back onto its
    footprint) ahead of it, and again until the plan is due; the replanner does not see those
    steps (its chain's root stays where the feet are).

    Args:
        replanner: the warm planning state; its plan is the one ``generator`` walks, its
            footprint 2 is the generator's step 0.
        generator: the pattern generator.
        drift: landing errors given to each step just before its lift-off (`StepDrift`).
        budget_ms: wall-time budget of each replan [ms] (the strategy's default when None).
        slowdown: the planner slowdown factor (>= 1): a plan is due after this times its
            measured compute time.
        record: called with each replan (`ReplanEvent`: its record, and the plan the
            generator got when it got one), e.g. `ControlLoop.record`; ``records`` keeps them
            too.
        walked: steps of the generator before the plan's (the look's turn, all landed).
        times: the compute time each replan counts (`ComputeTimes`; None: the measured one).
    """

    def __init__(
        self,
        replanner: Replanner,
        generator: PatternGenerator,
        *,
        drift: StepDrift | None = None,
        budget_ms: float | None = None,
        slowdown: float = 1.0,
        record: Callable[[ReplanEvent], None] | None = None,
        walked: int = 0,
        times: ComputeTimes | None = None,
    ):
        self.replanner = replanner
        self.times = ComputeTimes() if times is None else times
        self.generator = generator
        self.drift = drift
        if budget_ms is None and replanner.strategy == "timeout":
            budget_ms = STEP_PERIOD * 1000  # the strategy's default, on the slower machine
        self.budget_ms = None if budget_ms is None else budget_ms / slowdown
        self.slowdown = slowdown
        # the last delay [s] (slowdown times compute time) of a replan that tried fewer
        # steps (True) and of one that did not (False): what the next of each kind expects
        self.delays = {True: 0.0, False: 0.0}
        self.target = replanner.target.copy()
        self._targets = 0  # target changes (`set_target` calls) ...
        self._walked_targets = 0  # ... and those the generator has a plan for
        self.landed = 0  # steps of the plans landed
        self.inserted = walked  # steps not of the plans, all before the generator's `next`
        self.queued: _Queued | None = None
        self.requests: list[str] = []
        self.records: list[Replan] = []
        self._record = record
        self.limits = replanner.planner.step_limits.limits_left
        self.commanded: dict[int, Footstep] = {}  # by the generator's index of the step
        self._errors: dict[int, np.ndarray] = {}  # the landing errors, by the same index
        self._in_place: set[int] = set()
        self._stance = replanner.plan.footsteps[1]  # the sole the next step is from
        self._command(self.next, replanner.plan.footsteps[2] if replanner.plan.steps else None)

    @property
    def plan(self) -> Plan:
        """The plan the generator walks, re-rooted at every landing."""
        return self.queued.fallback.plan if self.queued is not None else self.replanner.plan

    @property
    def next(self) -> int:
        """The generator's index of the replanner's footprint 2 (the locked step)."""
        return self.landed + self.inserted

    def set_target(
        self, target: np.ndarray, *, obstacles: Sequence[Obstacle] | None = None
    ) -> None:
        """The hand's target moved to ``target`` (3,) [m], with the ground ``obstacles`` when
        they moved too (`Replanner.set_target`): ask for a replan."""
        self.target = np.array(target, dtype=float)
        self._targets += 1
        self.replanner.set_target(self.target, obstacles=obstacles)
        self.request("target moved")

    def request(self, reason: str) -> None:
        """Ask for a replan (made at the next `tick` when the planner is free)."""
        self.requests.append(reason)

    def on_landed(self, t: float, index: int, side: str, pose: tuple[float, float, float]) -> None:
        """The generator's step ``index`` landed at ``t`` [s], the ``side`` sole held at
        ``pose`` (x, y, yaw) [m, m, rad] by the controller. A step of the plans re-roots the
        replanner at ``pose`` and asks for a replan if one can correct the drift without adding
        steps (`Replanner.adjustable`): the hand task of the final reach takes up what is left,
        where a frozen posture would add steps in place at every landing. The next step is
        commanded within the step limits from ``pose`` (the module: the step's frame)."""
        self._stance = Footstep.at(side, np.asarray(pose, dtype=float))
        if index not in self._in_place:
            if self.queued is not None and len(self.replanner.plan.footsteps) < 3:
                self._drop("late: the walk passed the plan's last step")
            states = [self.replanner] + ([self.queued.fallback] if self.queued else [])
            for state in states:
                state.on_step_landed(side, pose)
            self.landed += 1
            if self.replanner.adjustable:
                self.request("landed step")
        queued, g = self.queued, self.generator
        if (
            queued is not None
            and self.replanner.strategy == "stop-and-go"
            and self.next < len(g.plan)
            and queued.due > t + g.timing.double_support
        ):
            self._step_in_place(queued)
        following = index + 1
        if following in self._in_place:
            self._command(following, g.plan[following])
        else:
            fs = self.plan.footsteps
            self._command(following, fs[2] if len(fs) > 2 else None)

    def tick(self, t: float) -> None:
        """At time ``t`` [s]: hand a due plan to the generator (or drop it), then replan if
        asked to and the planner is free."""
        queued, g = self.queued, self.generator
        if queued is not None:
            started = max(g.first_modifiable - self.inserted, self.landed)  # of the plans
            free = queued.landed + queued.locked  # the first step it was free to move
            if started > free:  # has lifted off
                self._drop(f"late: step {free} lifted off before the plan was due")
            elif g.finished:  # recorded, though not due yet: the walk will not see it
                self._drop("late: the walk had ended")
            elif t >= queued.due - 1e-9:
                self._apply(t)
        if self.requests and self.queued is None and not g.finished:
            self._replan(t)

    def _replan(self, t: float) -> None:
        reason = ", ".join(dict.fromkeys(self.requests))
        self.requests.clear()
        fallback = copy.copy(self.replanner)
        locked, fewer = self.replanner.locked, True
        if self.replanner.strategy != "stop-and-go":
            locked, fewer = self._lock(locked)
        grow = self._targets != self._walked_targets  # else the drift alone: no more steps
        result = self.replanner.replan(budget_ms=self.budget_ms, grow=grow, fewer=fewer)
        result = replace(result, ms=self.times.count(result.ms))
        delay = self.delays[result.searched] = self.slowdown * result.ms / 1000.0
        if not result.accepted:
            self._log(Replan(t, result.ms, reason, accepted=False, detail=result.reason))
            return
        due = t + delay
        self.queued = _Queued(
            t, reason, result, due, self.landed, locked, fallback, targets=self._targets
        )

    def _lock(self, locked: int) -> tuple[int, bool]:
        """Lock the footprints whose steps lift off before the replan is expected, from its own
        expected delay (`AHEAD` times the last of its kind); return the lock and whether it
        tries fewer steps: only if a pair stays free when locked for that search's longer
        delay. (Locked for a late search's delay, a plain retry froze 13 to 17 of 14 to 18
        links and changed nothing; docs/reliability.md, class 61.)"""
        replanner, start = self.replanner, self.generator.time
        fewer = replanner.removable(
            max(locked, self._lifting_off(start + AHEAD * self.delays[True]))
        )
        replanner.locked = max(locked, self._lifting_off(start + AHEAD * self.delays[fewer]))
        if not replanner.adjustable:  # `frozen` with every free link locked: it would
            replanner.locked = locked  # only add steps; it may be in time
        return replanner.locked, fewer

    def _lifting_off(self, t: float) -> int:
        """How many of the plan's footprints, from the generator's next step, are to keep: the
        next one and those whose steps lift off by ``t`` [s] on the generator's clock (a walk
        after a stand-up starts its clock at 0) (at most the plan's steps)."""
        g, first = self.generator, self.next
        steps = self.replanner.links.size // 3
        later = sum(
            g.lift_off_time(j) <= t for j in range(first + 1, min(len(g.plan), first + steps))
        )
        return min(1 + later, steps)

    def _apply(self, t: float) -> None:
        queued, g = cast(_Queued, self.queued), self.generator
        self.queued = None
        first = max(g.first_modifiable, self.next)
        planned = self.replanner.plan.footsteps[2 + first - self.next :]
        g.replace_steps(first, planned)
        self._walked_targets = queued.targets
        if first == self.next:  # its first step has not lifted off: commanded anew
            self._command(first, planned[0] if planned else None)
        detail = queued.result.reason
        if queued.in_place:
            detail = f"{detail}; " if detail else ""
            detail += f"{queued.in_place} steps in place while it was late"
        record = Replan(
            queued.t,
            queued.result.ms,
            queued.reason,
            steps=queued.result.plan.steps,
            applied_at=t,
            detail=detail,
        )
        self._log(record, self.replanner.plan)

    def _drop(self, why: str) -> None:
        queued = cast(_Queued, self.queued)
        self.queued = None
        self.replanner = queued.fallback
        self.replanner.set_target(self.target)  # the newest target stays
        self._log(
            Replan(
                queued.t,
                queued.result.ms,
                queued.reason,
                accepted=False,
                steps=queued.result.plan.steps,
                detail=why,
            )
        )
        self.request("retry")

    def _log(self, replan: Replan, plan: Plan | None = None) -> None:
        """Keep ``replan`` and hand it out (the ``plan`` the generator got, if it got one)."""
        self.records.append(replan)
        if self._record is not None:
            self._record(ReplanEvent(replan, plan))

    def _step_in_place(self, queued: _Queued) -> None:
        """Insert two steps in place before the generator's next step (which has not started):
        the foot that would swing, then the other, each back onto its footprint."""
        g, k = self.generator, self.next
        left, right = g.footprints[:2]
        first, second = (left, right) if g.plan[k].side == "left" else (right, left)
        g.replace_steps(k, (first, second, *g.plan[k:]))
        self._in_place = {i + 2 if i >= k else i for i in self._in_place} | {k, k + 1}
        self._errors = {i + 2 if i >= k else i: e for i, e in self._errors.items()}
        self.commanded = {i + 2 if i >= k else i: f for i, f in self.commanded.items()}
        self.inserted += 2
        queued.in_place += 2

    def _command(self, index: int, target: Footstep | None) -> None:
        """Command the generator's step ``index`` (not started) to ``target`` within the step
        limits from the stance sole, plus its landing error (drawn once per step; none for a
        step in place); None: no step there."""
        g = self.generator
        if target is None or index >= len(g.plan):
            return
        planner = self.replanner.planner
        obstacles = self.replanner.clearance.obstacles
        margin = planner.obstacle_margin
        commanded = guarded_step(self._stance, target, self.limits, obstacles, planner.sole, margin)
        self.commanded[index] = commanded
        if index not in self._errors:
            drift = None if index in self._in_place else self.drift
            self._errors[index] = np.zeros(3) if drift is None else drift.error()
        g.set_step(index, moved(commanded, self._errors[index]))
