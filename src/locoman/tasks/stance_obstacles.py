"""Ground obstacles for a plan from a stance whose sole stands on one of them.

The planner refuses a start with a sole on an obstacle, so a plan from such a stance must be
given the obstacles without that overlap. Leaving the obstacle out let the plan put its next
footprint anywhere on it: the MuJoCo wall sweep seed 82, run 38, planned the right foot 7 cm
from the centre of the ball its toe overlapped, and the step kicked the ball 5 m away
(docs/reliability.md, class 35). `clear_of_stance` shrinks a disc instead, until the sole
stands ``margin`` clear of it (its other footprints keep off what is left); an obstacle that
cannot shrink so (a polygon, or a disc the sole covers that far) is left out, as before.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterable, Sequence

import numpy as np

from locoman.robots import SoleGeometry
from locoman.tasks.obstacles import DiscObstacle, Obstacle


def clear_of_stance(
    obstacles: Sequence[Obstacle],
    feet: Iterable[np.ndarray],
    sole: SoleGeometry,
    margin: float,
) -> list[Obstacle]:
    """``obstacles`` with every one a sole of ``feet`` (poses (x, y, yaw) [m, m, rad]) overlaps
    shrunk to leave those soles ``margin`` [m] clear (a disc), or left out (see the module);
    the others as they are."""
    poses = [np.asarray(f, dtype=float) for f in feet]
    out: list[Obstacle] = []
    for o in obstacles:
        gap = min((o.clearance(pose, sole)[0] for pose in poses), default=np.inf)
        if gap >= 0:
            out.append(o)
        elif isinstance(o, DiscObstacle) and o.radius + gap - margin > 0:
            out.append(dataclasses.replace(o, radius=o.radius + gap - margin))
    return out
