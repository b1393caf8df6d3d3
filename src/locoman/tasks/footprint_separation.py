"""Self-collision of the virtual chain: consecutive footprints do not overlap.

A sound separating-line condition on the sole rectangles: the inner corners of footprint j lie
beyond the inner edge line of footprint j-1 by a gap, and the inner corners of footprint j-1
beyond the inner edge line of footprint j. Either half alone proves the rectangles disjoint;
both keep the test symmetric. A link's rows depend on that link only: (dx, dy, dyaw) of j in
the frame of j-1. Inner corners are the two on the side facing the other foot (valid for
|dyaw| < pi/2, far beyond any step limit).
"""

from __future__ import annotations

import math

import numpy as np

from locoman.compiled import compiled
from locoman.robots import SoleGeometry
from locoman.tasks.base import MinimumTask
from locoman.tasks.state import AugmentedState


@compiled
def _separation_rows(
    links: np.ndarray, signs: np.ndarray, half_l: float, half_w: float
) -> tuple[np.ndarray, np.ndarray]:
    """`FootprintSeparationTask.link_rows` on (k, 3) ``links`` and (k,) ``signs`` (+1 left),
    for a sole of half length and half width ``half_l``, ``half_w`` [m] (compiled)."""
    k = links.shape[0]
    values = np.empty(4 * k)
    J = np.zeros((4 * k, 3 * k))
    blocks = J.reshape(k, 4, k, 3)  # a view: link j's rows depend on link j only
    for j in range(k):
        dx, dy, th = links[j, 0], links[j, 1], links[j, 2]
        sign = signs[j]
        c, s = math.cos(th), math.sin(th)
        w = sign * half_w
        # the front (x = half_l) and back (x = -half_l) inner corners: y_a, the one of j
        # (y = -sign half_w) in the frame of j-1, lateral coordinate; y_b, the one of j-1
        # (y = +sign half_w) in the frame of j
        y_a0 = dy + s * half_l - c * w
        y_a1 = dy + s * -half_l - c * w
        y_b0 = -s * (half_l - dx) + c * (w - dy)
        y_b1 = -s * (-half_l - dx) + c * (w - dy)
        values[4 * j] = sign * y_a0 - half_w
        values[4 * j + 1] = sign * y_a1 - half_w
        values[4 * j + 2] = -sign * y_b0 - half_w
        values[4 * j + 3] = -sign * y_b1 - half_w
        # d(sign y_a) / d(dx, dy, dyaw), then d(-sign y_b) / d(dx, dy, dyaw)
        sw = s * w
        block = blocks[j, :, j, :]
        block[0, 1] = block[1, 1] = sign
        block[0, 2] = sign * (c * half_l + sw)
        block[1, 2] = sign * (c * -half_l + sw)
        block[2, 0] = block[3, 0] = -sign * s
        block[2, 1] = block[3, 1] = sign * c
        block[2, 2] = sign * (c * (half_l - dx) + s * (w - dy))
        block[3, 2] = sign * (c * (-half_l - dx) + s * (w - dy))
    return values, J


class FootprintSeparationTask(MinimumTask):
    """Inequality task: 4 rows per virtual link, each a corner's distance beyond an edge line [m].

    Args:
        sole: the sole rectangle.
        gap: minimal distance of each inner corner beyond the other footprint's inner edge [m].
    """

    name = "footprint_separation"
    what = "footprint gap"

    def __init__(self, sole: SoleGeometry, *, gap: float = 0.01):
        self.sole = sole
        self.set_target(gap)
        self._cx = np.array([sole.length / 2, -sole.length / 2])[None, :]  # inner corners' x
        self._sign_cache: dict[tuple[str, ...], np.ndarray] = {}

    def evaluate(self, state: AugmentedState) -> tuple[np.ndarray, np.ndarray]:
        k = state.n_links
        values, J_chain = self.link_rows(state.chain, state.sides[2:])
        return values, state.augment(np.zeros((4 * k, state.nv)), J_chain)

    def link_rows(self, chain: np.ndarray, sides: tuple[str, ...]) -> tuple[np.ndarray, np.ndarray]:
        """``(values, jacobian)``: the (4k,) values of the links ``chain`` (3k,) placing
        footprints of ``sides``, and their (4k, 3k) derivative w.r.t. the links (block
        diagonal: a link's 4 values depend on its own (dx, dy, dyaw) only). (A compiled loop:
        k is small, and numpy's per-call cost on (k, 2) arrays exceeds the arithmetic.)"""
        links = np.ascontiguousarray(chain, dtype=float).reshape(-1, 3)
        signs = self._signs(sides)
        if links.shape[0] != signs.shape[0]:
            raise ValueError(f"{links.shape[0]} links but {signs.shape[0]} sides")
        return _separation_rows(links, signs, self.sole.length / 2, self.sole.width / 2)

    def _signs(self, sides: tuple[str, ...]) -> np.ndarray:
        """(k,) +1 for a left footprint, -1 for a right one (kept per ``sides``)."""
        sign = self._sign_cache.get(sides)
        if sign is None:
            sign = np.array([1.0 if s == "left" else -1.0 for s in sides], dtype=float)
            self._sign_cache[sides] = sign
        return sign
