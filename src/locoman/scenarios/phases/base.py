"""What the phases share: a phase that is done at once (`Done`), one judged at its end
(`Judged`), and the run's time limit."""

from __future__ import annotations

from collections.abc import Callable

from locoman.scenarios.loop import ControlLoop, Phase
from locoman.scenarios.verdict import Verdict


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
    """The verdict once the simulated time reaches the settings' ``max_time`` and the loop's
    ``extra_time`` (the reach's confirmations, `Confirmation`), else None."""
    limit = loop.settings.max_time + loop.extra_time
    if loop.simulator.time >= limit:
        return Verdict(f"the hand did not settle on its target within {limit:g} s")
    return None
