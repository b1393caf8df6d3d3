"""Replanning in the loop: the replanner's plans reach the pattern generator in simulated time.

The replanner (`Replanner`) runs synchronously, but a plan it makes reaches the pattern
generator only once its measured compute time has passed in simulated time: the result waits
in a queue with its due time, the generator walking the previous plan meanwhile (the planner is
busy: requests made then wait for the next replan). The footprint the next (or the current)
swing heads to is locked in every replan, so a plan stays valid as long as no step it was free
to move has lifted off before it is due; a plan that is late in that sense, or due after the
walk has ended, is dropped, and so is a failed one: the previous plan goes on. Every replan is
recorded (`Replan`): when it was asked for and why, its compute time, whether the generator
got it, when, and its steps.

Landings re-root the replanner at the landed sole pose (`Replanner.on_step_landed`), in the
state of the queued plan and in that of the executing one alike, so that dropping a queued plan
returns to the executing one with every landing applied. Only steps not yet started change in
the generator (`PatternGenerator.replace_steps` from `PatternGenerator.first_modifiable`).
"""

from __future__ import annotations

import copy
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import cast

import numpy as np

from locoman.planning import Footstep, Plan, Replanner
from locoman.planning.replanner import ReplanResult
from locoman.scenarios.disturbances import StepDrift
from locoman.scenarios.result import Replan, ReplanEvent
from locoman.tasks import Obstacle
from locoman.walking import PatternGenerator


@dataclass
class _Queued:
    """A plan waiting for its due time [s], with the executing state to fall back on."""

    t: float
    reason: str
    result: ReplanResult
    due: float
    landed: int  # steps of the plans landed when it was computed
    fallback: Replanner = field(repr=False)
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
        record: called with each replan (`ReplanEvent`: its record, and the plan the
            generator got when it got one), e.g. `ControlLoop.record`; ``records`` keeps them
            too.
    """

    def __init__(
        self,
        replanner: Replanner,
        generator: PatternGenerator,
        *,
        drift: StepDrift | None = None,
        budget_ms: float | None = None,
        record: Callable[[ReplanEvent], None] | None = None,
    ):
        self.replanner = replanner
        self.generator = generator
        self.drift = drift
        self.budget_ms = budget_ms
        self.target = replanner.target.copy()
        self.landed = 0  # steps of the plans landed
        self.inserted = 0  # steps in place inserted, all before the generator's step `next`
        self.queued: _Queued | None = None
        self.requests: list[str] = []
        self.records: list[Replan] = []
        self._record = record
        self._in_place: set[int] = set()
        self._drifted: dict[int, Footstep] = {}
        self._drift_step(self.next)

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
        self.replanner.set_target(self.target, obstacles=obstacles)
        self.request("target moved")

    def request(self, reason: str) -> None:
        """Ask for a replan (made at the next `tick` when the planner is free)."""
        self.requests.append(reason)

    def on_landed(self, t: float, index: int, side: str, pose: tuple[float, float, float]) -> None:
        """The generator's step ``index`` landed at ``t`` [s], the ``side`` sole measured at
        ``pose`` (x, y, yaw) [m, m, rad]. A step of the plans re-roots the replanner and asks
        for a replan if one can correct the drift without adding steps
        (`Replanner.adjustable`): the hand task of the final reach takes up what is left,
        where a frozen posture would add steps in place at every landing."""
        if index not in self._in_place:
            states = [self.replanner] + ([self.queued.fallback] if self.queued else [])
            for state in states:
                state.on_step_landed(side, pose)
            self.landed += 1
            self._drift_step(self.next)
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

    def tick(self, t: float) -> None:
        """At time ``t`` [s]: hand a due plan to the generator (or drop it), then replan if
        asked to and the planner is free."""
        queued, g = self.queued, self.generator
        if queued is not None:
            started = max(g.first_modifiable - self.inserted, self.landed)  # of the plans
            if started > queued.landed + 1:  # a step it was free to move has lifted off
                self._drop(f"late: step {queued.landed + 1} lifted off before the plan was due")
            elif t >= queued.due - 1e-9:
                if g.finished:
                    self._drop("late: the walk had ended")
                else:
                    self._apply(t)
        if self.requests and self.queued is None and not g.finished:
            self._replan(t)

    def _replan(self, t: float) -> None:
        reason = ", ".join(dict.fromkeys(self.requests))
        self.requests.clear()
        fallback = copy.copy(self.replanner)
        result = self.replanner.replan(budget_ms=self.budget_ms)
        if not result.accepted:
            self._log(Replan(t, result.ms, reason, accepted=False, detail=result.reason))
            return
        due = t + result.ms / 1000.0
        self.queued = _Queued(t, reason, result, due, self.landed, fallback)

    def _apply(self, t: float) -> None:
        queued, g = cast(_Queued, self.queued), self.generator
        self.queued = None
        first = max(g.first_modifiable, self.next)
        planned = self.replanner.plan.footsteps[2 + first - self.next :]
        steps = [self._drifted.get(first + i, f) for i, f in enumerate(planned)]
        g.replace_steps(first, steps)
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
        self._drifted = {i + 2 if i >= k else i: f for i, f in self._drifted.items()}
        self.inserted += 2
        queued.in_place += 2

    def _drift_step(self, index: int) -> None:
        """Give the generator's step ``index`` (not started) its landing error."""
        g = self.generator
        if self.drift is None or self.drift.scale == 0.0 or index >= len(g.plan):
            return
        self._drifted[index] = self.drift.displace(g.plan[index])
        g.set_step(index, self._drifted[index])
