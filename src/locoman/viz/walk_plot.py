"""Plot of a generated walk: footprints, CoM and ZMP in the plane, and x, y, sole heights over
time (docs/img/walking_forward.png is made with it)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.axes import Axes

from locoman.robots import SoleGeometry, load_description
from locoman.viz.footprints import SIDE_COLORS, draw_footprints, plane_figure, sole_corners
from locoman.walking import WalkTrajectory

# label, WalkTrajectory field (n, >= 2), line style
CURVES: tuple[tuple[str, str, dict[str, Any]], ...] = (
    ("CoM", "com", {"color": "k", "linewidth": 1.6}),
    ("ZMP reference", "zmp_ref", {"color": "tab:green", "linewidth": 1.0}),
    ("cart-table ZMP", "zmp", {"color": "tab:orange", "linestyle": ":", "linewidth": 1.4}),
)


def plot_walk(
    trajectory: WalkTrajectory,
    path: str | Path,
    *,
    sole: SoleGeometry | None = None,
    title: str = "ZMP preview control walk",
) -> None:
    """Save a PNG of ``trajectory`` to ``path``: the footprints as ``sole`` rectangles (the
    default robot's when None; the starting feet dashed, the steps numbered from 1),
    the CoM, ZMP reference and cart-table ZMP in the plane; below, x and y over time and the
    sole heights, single support shaded."""
    sole = load_description().sole if sole is None else sole
    soles = sole_corners(trajectory.footprints, length=sole.length, width=sole.width)
    figure, grid, plane = plane_figure(np.vstack([*soles, trajectory.com[:, :2]]), min_height=1.6)
    draw_footprints(plane, trajectory.footprints, soles)
    for label, field, style in CURVES:
        plane.plot(*getattr(trajectory, field)[:, :2].T, label=label, **style)
    plane.set_aspect("equal")
    plane.autoscale_view()
    plane.margins(0.03)
    plane.set_xlabel("x [m]")
    plane.set_ylabel("y [m]")
    plane.set_title(f"{title}: {len(trajectory.footprints) - 2} steps, z_c = {trajectory.zc:.3f} m")
    plane.legend(loc="center left", bbox_to_anchor=(1.0, 0.5), fontsize=8)

    single = trajectory.support != "double"
    for column, name in enumerate("xy"):
        panel = figure.add_subplot(grid[1, column])
        _shade(panel, trajectory.t, single)
        for label, field, style in CURVES:
            panel.plot(trajectory.t, getattr(trajectory, field)[:, column], label=label, **style)
        panel.set_xlabel("t [s]")
        panel.set_ylabel(f"{name} [m]")
        panel.set_title(f"{name} over time (single support shaded)", fontsize=9)
    heights = figure.add_subplot(grid[1, 2])
    _shade(heights, trajectory.t, single)
    for side, foot in (("left", trajectory.left), ("right", trajectory.right)):
        heights.plot(trajectory.t, foot.position[:, 2], color=SIDE_COLORS[side], label=side)
    heights.set_ylim(top=1.3 * max(float(trajectory.left.position[:, 2].max()), 1e-3))
    heights.set_xlabel("t [s]")
    heights.set_ylabel("sole height [m]")
    heights.set_title("swing feet", fontsize=9)
    heights.legend(loc="upper right", ncols=2, fontsize=8)
    figure.savefig(path, dpi=110)


def _shade(panel: Axes, t: np.ndarray, single: np.ndarray) -> None:
    """Grey bands over the runs of samples where ``single`` is true."""
    edges = np.flatnonzero(np.diff(np.concatenate([[0], single.astype(int), [0]])))
    for start, stop in zip(edges[::2], edges[1::2], strict=True):
        panel.axvspan(t[start], t[min(stop, len(t) - 1)], color="0.92", linewidth=0)
