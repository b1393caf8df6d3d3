"""The run's goal: what the latest estimate of the target object asks of the robot, computed
once per perception update from the scenario's hooks."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from locoman.perception import TargetModel
from locoman.scenarios.scenario import Scenario
from locoman.sim.objects import ObjectState
from locoman.tasks import Obstacle


@dataclass(frozen=True)
class Goal:
    """The target object estimated at ``position``, and what follows from it.

    Attributes:
        position: (3,) the object's estimated position [m].
        grasp_point: (3,) where the palm point goes (`Scenario.grasp_point` of the object at
            ``aim``: its estimate, or where a `Predictor` says the hand meets it) [m].
        gaze_point: (3,) where the cameras look while walking: the point of the object they
            measure (`TargetModel.seen_point`), as the scenario looks at it from the cameras'
            midpoint at the update (`Scenario.gaze_point`) [m].
        obstacles: the scene's ground obstacles (`Scenario.obstacles`).
        footprint: the ground the object covers at ``position`` (`Scenario.footprint`).
        eye: (3,) the cameras' midpoint at the update [m].
    """

    position: np.ndarray
    grasp_point: np.ndarray
    gaze_point: np.ndarray
    obstacles: tuple[Obstacle, ...]
    footprint: tuple[Obstacle, ...]
    eye: np.ndarray

    @classmethod
    def of(
        cls,
        scenario: Scenario,
        position: np.ndarray,
        *,
        eye: np.ndarray,
        target: TargetModel,
        aim: np.ndarray | None = None,
    ) -> Goal:
        """The goal of ``scenario`` for its object estimated at ``position`` (3,), seen from
        ``eye`` (3,) [m] by a pipeline looking for ``target``, the hand meeting it at ``aim``
        (3,) [m] (None: at ``position``)."""
        position = np.asarray(position, dtype=float)
        at = position if aim is None else np.asarray(aim, dtype=float)
        state = ObjectState(scenario.target_object, at, np.eye(3), np.zeros(3))
        return cls(
            position=position,
            grasp_point=scenario.grasp_point(state),
            gaze_point=scenario.gaze_point(eye, target.seen_point(position)),
            obstacles=tuple(scenario.obstacles()),
            footprint=tuple(scenario.footprint(position)),
            eye=np.asarray(eye, dtype=float),
        )

    @property
    def ground(self) -> list[Obstacle]:
        """Every ground obstacle the footprints keep off: the scene's and the object's."""
        return [*self.obstacles, *self.footprint]
