"""How far a pull segment may open the leaf at each sample of its walk: the feet on the ground
then keep off it.

A segment's steps (`stance_steps`) start from the stance the last walk left: after the
approach it may be staggered, a foot ahead near the leaf (run 12 of the door's MuJoCo sweep
seed 91: the right foot 0.29 m ahead of the left, 3 cm from the leaf). The leaf turns with the
hand and the hand follows the walk's progress; a foot stands where it is until its step
lifts off, so what must keep off the leaf is each footprint while it is on the ground, at the
angles the leaf has then. `open_along` computes the hand's angle per sample of the walk: the
walk's progress, held back wherever the feet on the ground (in that support phase or any
later one) would be overlapped further on.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from locoman.planning import Footstep
from locoman.robots import SoleGeometry
from locoman.tasks import Obstacle
from locoman.walking import PatternGenerator
from locoman.walking.schedule import Phase
from locoman.walking.stretch import Stretch

SWEEP_STEP = math.radians(1.0)
"""[rad] the footprints keep off the leaf at every angle they see, this apart."""


@dataclass(frozen=True)
class Opening:
    """The leaf's angle along a segment's walk.

    Attributes:
        angles: (n,) the hand's hinge angle at each sample of the walk's stretch [rad].
        reached: the angle at the walk's end [rad] (below the aim: the last stance holds the
            leaf back).
        clear: False when a foot on the ground would be overlapped already at the start.
    """

    angles: np.ndarray
    reached: float
    clear: bool


def contact_feet(phase: Phase) -> tuple[Footstep, ...]:
    """The footprints on the ground in ``phase`` (both in double support, else the stance)."""
    feet = (phase.left, phase.right)
    if phase.target is None:
        return feet
    return tuple(f for f in feet if f.side != phase.target.side)


def open_along(
    stretch: Stretch,
    share: np.ndarray,
    start: float,
    aim: float,
    clearance: Callable[[Footstep, float], float],
) -> Opening:
    """The hand's hinge angle per sample of a segment's walk from ``start`` to ``aim`` [rad].

    Args:
        stretch: the walk's samples (`PatternGenerator.advance` over the whole walk).
        share: (n,) the walk's progress per sample, in [0, 1] (the leaf at ``start`` +
            ``share`` (``aim`` - ``start``) if nothing holds it back).
        clearance: the sole at a footprint from the leaf at a hinge angle [m] (< 0: on it).

    A footprint on the ground may see the leaf at every angle up to the one where its
    clearance would first drop below 0 (a foot that stands within the clearance at the start,
    as a drifted stance may: below its clearance then, the leaf coming no nearer). The angle
    of a sample is capped by the feet on the ground in its phase and in every later one (the
    leaf does not close again).
    """
    grid = np.linspace(start, aim, 1 + max(1, math.ceil((aim - start) / SWEEP_STEP)))
    first = stretch.phases[int(stretch.phase[0])]
    initial = (first.left, first.right)  # the feet standing at the start
    seen: dict[Footstep, float] = {}

    def allowed(foot: Footstep) -> float:
        """The largest angle of the grid up to which ``foot`` keeps off the leaf (-inf: on it
        at the start)."""
        if foot not in seen:
            gaps = np.array([clearance(foot, float(a)) for a in grid])
            floor = min(0.0, float(gaps[0])) if foot in initial else 0.0
            below = np.flatnonzero(gaps < floor - 1e-12)
            if not below.size:
                seen[foot] = float(aim)
            else:
                seen[foot] = float(grid[below[0] - 1]) if below[0] > 0 else -math.inf
        return seen[foot]

    phases = sorted(set(int(p) for p in stretch.phase))
    cap = {p: min(allowed(f) for f in contact_feet(stretch.phases[p])) for p in phases}
    later = math.inf
    for p in reversed(phases):  # the cap of a phase: its feet's and every later phase's
        later = cap[p] = min(cap[p], later)
    caps = np.array([cap[int(p)] for p in stretch.phase])
    walk = start + np.clip(share, 0.0, 1.0) * (aim - start)
    rate = float(np.max(np.diff(walk), initial=0.0))  # the walk's fastest per sample
    angles = np.minimum(walk, caps)
    for k in range(1, angles.size):  # a held-back leaf catches up no faster than that
        angles[k] = min(angles[k], angles[k - 1] + rate)
    clear = bool(np.all(np.isfinite(caps)))
    reached = float(min(aim, cap[phases[-1]])) if clear else start
    return Opening(angles, reached, clear)


def walk_opening(
    generator: PatternGenerator,
    steps: tuple[Footstep, ...],
    angles: tuple[float, float],
    obstacles: Callable[[float], list[Obstacle]],
    sole: SoleGeometry,
) -> Opening:
    """The leaf's angle along the walk of a fresh ``generator`` through ``steps`` from
    ``angles`` = (start, aim) [rad] (`open_along`; the generator is run to the walk's end):
    the walk's progress is the CoM reference's share of the way to the midpoint of the last
    two steps; the leaf at a hinge angle is ``obstacles(angle)``, the feet ``sole``s."""
    c0 = generator.sample().com[:2]
    if len(steps) > 1:
        way = np.array([steps[-1].x + steps[-2].x, steps[-1].y + steps[-2].y]) / 2.0 - c0
    else:
        way = np.array([steps[-1].x, steps[-1].y]) - c0 if steps else np.zeros(2)
    stretch = generator.advance(generator.phases[-1].end)
    share = np.clip((stretch.com[:, :2] - c0) @ way / max(float(way @ way), 1e-12), 0.0, 1.0)

    def clearance(foot: Footstep, angle: float) -> float:
        pose = np.array([foot.pose])
        return min(float(o.clearances(pose, sole)[0][0]) for o in obstacles(angle))

    return open_along(stretch, share, *angles, clearance)
