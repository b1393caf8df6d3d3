"""A judgement that ends a phase of a run, or the run (`Phase.tick`, `Scenario.watch`)."""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class Verdict:
    """Why a phase (or the run) ends.

    Attributes:
        reason: why it failed, judged from the simulated world ("" when it ended as planned).
        task_error: the run's task error [m] when the judge measured it (e.g. the balloon's
            centre to the palms' midpoint); None: the run measures the palm point to the grasp
            point in the simulated world.
        extra: measured quantities for the result, by name.
    """

    reason: str
    task_error: float | None = None
    extra: dict[str, float] = field(default_factory=dict)
