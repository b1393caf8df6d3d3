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

from locoman.robots import SoleGeometry
from locoman.tasks.base import MinimumTask
from locoman.tasks.state import AugmentedState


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
        values, blocks = self.link_rows(state.chain, state.sides[2:])
        J_chain = np.zeros((4 * k, 3 * k))
        links = np.arange(k)[:, None, None]
        J_chain[4 * links + np.arange(4)[:, None], 3 * links + np.arange(3)] = blocks
        return values, state.augment(np.zeros((4 * k, state.nv)), J_chain)

    def link_rows(self, chain: np.ndarray, sides: tuple[str, ...]) -> tuple[np.ndarray, np.ndarray]:
        """``(values, blocks)``: the (4k,) values of the links ``chain`` (3k,) placing
        footprints of ``sides``, and (k, 4, 3) the derivative of each link's 4 values w.r.t.
        its own (dx, dy, dyaw). (A loop on floats: k is small, and numpy's per-call cost
        on (k, 2) arrays exceeds the arithmetic.)"""
        half_l, half_w = self.sole.length / 2, self.sole.width / 2
        values: list[float] = []
        blocks: list[float] = []
        links = np.asarray(chain, dtype=float).reshape(-1, 3).tolist()
        for (dx, dy, th), side in zip(links, sides, strict=True):
            sign = 1.0 if side == "left" else -1.0
            c, s = math.cos(th), math.sin(th)
            w = sign * half_w
            a_front, a_back = [], []
            b_rows = []
            for cx in (half_l, -half_l):  # the front and back inner corners
                # inner corner of j (y = -sign half_w) in the frame of j-1, lateral coordinate
                y_a = dy + s * cx - c * w
                # inner corner of j-1 (y = +sign half_w) in the frame of j
                y_b = -s * (cx - dx) + c * (w - dy)
                a_front.append(sign * y_a - half_w)
                a_back.append(-sign * y_b - half_w)
                b_rows.append((sign * (c * cx + s * w), sign * (c * (cx - dx) + s * (w - dy))))
            values += a_front + a_back
            (a0, b0), (a1, b1) = b_rows
            blocks += [0.0, sign, a0, 0.0, sign, a1]  # d(sign y_a) / d(dx, dy, dyaw)
            blocks += [-sign * s, sign * c, b0, -sign * s, sign * c, b1]  # d(-sign y_b) / ...
        return np.array(values), np.array(blocks).reshape(-1, 4, 3)

    def _signs(self, sides: tuple[str, ...]) -> np.ndarray:
        """(k, 1) +1 for a left footprint, -1 for a right one (kept per ``sides``)."""
        sign = self._sign_cache.get(sides)
        if sign is None:
            sign = np.array([1.0 if s == "left" else -1.0 for s in sides])[:, None]
            self._sign_cache[sides] = sign
        return sign
