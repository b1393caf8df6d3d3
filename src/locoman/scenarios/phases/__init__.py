"""The phases of a run on its `ControlLoop`: walk, reach, the scenario's phase after the grasp
(the door's pull) and the watches judged alongside (the balloon's); each behind `Phase`
(``tick(t) -> Verdict | None``).

Only the protocol and the after-grasp hand-over are imported here (`Scenario` uses them); the
phases themselves are in their modules (``walk``, ``reach``, ``stand``, ``approach``, ``pull``,
``watch``).
"""

from locoman.scenarios.loop import AfterGrasp, Phase
from locoman.scenarios.phases.base import Done, Judged

__all__ = ["AfterGrasp", "Done", "Judged", "Phase"]
