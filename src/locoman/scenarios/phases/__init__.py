"""The phases of a run on its `ControlLoop`: walk, reach, the scenario's phase after the grasp
(the door's pull) and the watches judged alongside (the balloon's); each behind `Phase`
(``tick(t) -> Verdict | None``).

Only the protocol, the after-grasp hand-over (`locoman.scenarios.handover`) and the small
phases are imported here; the phases themselves are in their modules (``walk``, ``reach``,
``pull``, ``watch``).
"""

from locoman.scenarios.handover import AfterGrasp
from locoman.scenarios.loop import Phase
from locoman.scenarios.phases.base import Done, Judged

__all__ = ["AfterGrasp", "Done", "Judged", "Phase"]
