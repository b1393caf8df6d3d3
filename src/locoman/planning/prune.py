"""Fewer steps: when a reached plan tries one step less, and a chain without a pair of planned
footprints.

Dropping footprints j and j+1 (one of each side) and merging their links into the next one keeps
the sides of every later footprint; the merged step is clipped into the step limits, so the
later footprints may move and the plan must be re-converged (the replanner does it).
"""

from __future__ import annotations

import numpy as np

from locoman.geometry import relative, stance_midpoint
from locoman.planning.chain import FootstepChain
from locoman.planning.step_bound import fewest_steps
from locoman.tasks import AugmentedState, StepLimitsTask


def without_pair(
    chain: FootstepChain, links: np.ndarray, step_limits: StepLimitsTask, *, locked: int = 0
) -> list[np.ndarray]:
    """When the chain has more than two steps above the fewest its final stance needs: the
    links (3k - 6,) without the last free pair of footprints before the final stance, then
    without the first one (after the ``locked`` footprints); else no candidate. The merged
    link is never the last one (the final stance keeps its two footprints)."""
    k = links.size // 3
    if k - locked < 4:  # (checked first: it needs no footstep poses)
        return []
    poses = chain.footsteps(links)
    start, final = stance_midpoint(poses[0], poses[1]), stance_midpoint(poses[-1], poses[-2])
    if k <= fewest_steps(start, final, step_limits.limits_left) + 2:
        return []
    candidates = []
    for j in sorted({k - 4, locked}, reverse=True):  # drop footprints j + 1 and j + 2
        merged = chain.links_from_footsteps(np.delete(poses[2:], [j, j + 1], axis=0))
        candidates.append(step_limits.clip(merged, chain.sides(merged.size // 3)[2:]))
    return candidates


def removable(state: AugmentedState, step_limits: StepLimitsTask, locked: int) -> bool:
    """True when a reached plan should try one step less: its last step is a step in place, or
    it has more than one step above the fewest its final stance allows (never one of the first
    ``locked`` links)."""
    if state.n_links <= locked:
        return False
    step = relative(state.footsteps[-3], state.footsteps[-1])
    if np.linalg.norm(step[:2]) < 0.01 and abs(step[2]) < 0.02:
        return True
    start = stance_midpoint(state.footsteps[0], state.footsteps[1])
    final = stance_midpoint(state.footsteps[-1], state.footsteps[-2])
    return state.n_links > fewest_steps(start, final, step_limits.limits_left) + 1
