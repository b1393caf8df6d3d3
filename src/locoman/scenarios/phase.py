"""The hook of a scenario's phase after the grasp (`Scenario.after_grasp`): what the run hands
it, and what it hands back. The run calls it once the hand has reached and closed (or failed to
close: ``grasped``), unless the run has already failed."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from locoman.planning import Footstep, FootstepPlanner
from locoman.scenarios.result import Replan

if TYPE_CHECKING:
    from locoman.control.controller import WholeBodyController
    from locoman.control.reach_transfer import ReachTransfer
    from locoman.scenarios.runner import Observer, RunSettings
    from locoman.sim.protocol import Simulator


@dataclass
class AfterGrasp:
    """The run's state when the hand has closed on the target (or failed to).

    Attributes:
        simulator: the world, the object held.
        controller: the controller, its hand task in the stack at the grasp point.
        q_ref: (nq,) the configuration the controller integrates (its next tick starts there).
        transfer: the CoM and waist reference of the reach, arrived.
        recorder: the run's trace recorder (``add(q, sample, sim, ...)``, ``sole_pose``).
        planner: the run's footstep planner.
        settings: the run's `RunSettings`.
        grasped: whether the simulator's grasp engaged (the phase judges a run without it).
        observer: the run's observer of each control period, if any (`Observer`).
    """

    simulator: Simulator
    controller: WholeBodyController
    q_ref: np.ndarray
    transfer: ReachTransfer
    recorder: Any
    planner: FootstepPlanner
    settings: RunSettings
    grasped: bool = True
    observer: Observer | None = None


@dataclass
class PhaseOutcome:
    """What a phase after the grasp did.

    Attributes:
        reason: why it failed, judged from the simulated world ("" on success).
        footsteps: where the simulated soles landed, step by step.
        replans: its plannings.
        extra: measured quantities for the result (e.g. ``door_angle_deg``).
    """

    reason: str
    footsteps: list[Footstep] = field(default_factory=list)
    replans: list[Replan] = field(default_factory=list)
    extra: dict[str, float] = field(default_factory=dict)
