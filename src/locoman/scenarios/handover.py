"""The hand-over after the grasp (`AfterGrasp`): what `Scenario.after_grasp` starts from.

Its own module beside the loop, so that `Scenario` names it without importing the phases (which
import what a scenario's hooks feed: a cycle)."""

from __future__ import annotations

from dataclasses import dataclass

from locoman.scenarios.loop import ControlLoop, Reference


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
