"""What the phases share: the hand-over after the grasp (`AfterGrasp`), a phase that is done
at once (`Done`), one judged at its end (`Judged`), and the run's time limit."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from locoman.scenarios.loop import ControlLoop, Phase, Reference
from locoman.scenarios.verdict import Verdict


@dataclass(frozen=True)
class AfterGrasp:
    """The run when the hand has closed on the target (or failed to): what a scenario's phase
    after the grasp starts from (`Scenario.after_grasp`).

    Attributes:
        loop: the run's control loop, the hand task in the stack at the grasp point.
        held: the reach's reference at its end (the feet, the CoM and the waist it holds).
        grasped: whether the simulator's grasp engaged (the phase judges a run without it).
    """

    loop: ControlLoop
    held: Reference
    grasped: bool = True


class Done:
    """A phase that ends at once with ``verdict``, before any period."""

    def __init__(self, verdict: Verdict):
        self.verdict = verdict

    def tick(self, t: float) -> Verdict:
        del t
        return self.verdict


class Judged:
    """``phase``, its final verdict passed through ``judge`` (e.g. the door's angle)."""

    def __init__(self, phase: Phase, judge: Callable[[Verdict], Verdict]):
        self.phase = phase
        self.judge = judge

    def tick(self, t: float) -> Verdict | None:
        verdict = self.phase.tick(t)
        return None if verdict is None else self.judge(verdict)


def out_of_time(loop: ControlLoop) -> Verdict | None:
    """The verdict once the simulated time reaches the settings' ``max_time``, else None."""
    limit = loop.settings.max_time
    if loop.simulator.time >= limit:
        return Verdict(f"the hand did not settle on its target within {limit:g} s")
    return None
