"""A contender of ``locoman bench control``: another whole-body IK library on locoman's walk.

Each one is set up on the robot at a configuration with the stack's tasks as that library
writes them, priorities turned into weights (`WEIGHTS`; PlaCo keeps the soles hard), and
ticked on the pattern generator's samples with the palm and the gaze on a target. Its state is
read in locoman's conventions (Pinocchio's: ``q`` (nq,) with the base quaternion x, y, z, w;
``v`` (nv,) with the base twist in the base frame), untimed, to measure it in locoman's stack
(`level_gaps.LevelGaps`).
"""

from __future__ import annotations

from typing import Protocol

import numpy as np

from locoman.control import Gains
from locoman.robots import Robot
from locoman.walking import WalkSample

WEIGHTS = {"feet": 1e3, "com": 1e3, "waist": 1e2, "hand": 10.0, "gaze": 10.0, "posture": 0.1}
"""Weight of each task of a weighted contender: one decade or more per priority level."""


class Contender(Protocol):
    """One library's IK on the walk. ``law``: its name in the table; ``package``: the Python
    package it needs; ``rows``: the rows of its stack."""

    law: str
    package: str
    rows: int

    def __init__(self, robot: Robot, q: np.ndarray, *, dt: float, gains: Gains) -> None:
        """Set up at the configuration ``q`` (nq,) with the posture reference ``q``, period
        ``dt`` [s] and locoman's task ``gains`` [1/s]. Raises ImportError without the
        package."""

    def tick(self, sample: WalkSample, target: np.ndarray) -> None:
        """One timed tick: aim the feet and CoM at ``sample``, the palm and gaze at ``target``
        (3,) [m], solve and integrate the velocity over ``dt``."""

    def configuration(self) -> np.ndarray:
        """The current configuration (nq,) in locoman's convention."""

    def velocity(self, q: np.ndarray) -> np.ndarray:
        """The last tick's velocity (nv,) in locoman's convention, applied at ``q`` (nq,) (the
        configuration before the tick) [m/s, rad/s]."""
