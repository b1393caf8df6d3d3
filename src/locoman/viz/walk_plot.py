"""Plot of a generated walk: footprints, CoM and ZMP in the plane, and x, y, sole heights over
time (docs/img/walking_forward.png is made with it)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.patches import Polygon

from locoman.walking import WalkTrajectory

SIDE_COLORS = {"left": (0.15, 0.45, 1.0), "right": (1.0, 0.25, 0.2)}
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
    sole_length: float = 0.252,
    sole_width: float = 0.10,
    title: str = "ZMP preview control walk",
) -> None:
    """Save a PNG of ``trajectory`` to ``path``: the footprints as sole rectangles (sole_length x
    sole_width [m], JVRC-1's by default; the starting feet dashed, the steps numbered by plan
    index), the CoM, ZMP reference and cart-table ZMP in the plane; below, x and y over time and
    the sole heights, single support shaded."""
    half = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]]) * [sole_length / 2, sole_width / 2]
    soles = [
        half @ np.array([[math.cos(s.yaw), math.sin(s.yaw)], [-math.sin(s.yaw), math.cos(s.yaw)]])
        + [s.x, s.y]
        for s in trajectory.footprints
    ]
    extent = np.ptp(np.vstack([*soles, trajectory.com[:, :2]]), axis=0)
    plane_height = float(np.clip(10.0 * extent[1] / max(extent[0], 1e-9), 1.6, 5.0))  # [in]
    figure = Figure(figsize=(12, plane_height + 4.6), layout="constrained")
    grid = figure.add_gridspec(2, 3, height_ratios=(plane_height + 0.8, 3.8))

    plane = figure.add_subplot(grid[0, :])
    for i, (step, corners) in enumerate(zip(trajectory.footprints, soles, strict=True)):
        start = i < 2  # the two feet the walk starts from
        plane.add_patch(
            Polygon(
                corners,
                closed=True,
                facecolor=(*SIDE_COLORS[step.side], 0.08 if start else 0.18),
                edgecolor=SIDE_COLORS[step.side],
                linestyle="--" if start else "-",
                linewidth=1.0,
            )
        )
        if not start:
            plane.annotate(str(i - 2), (step.x, step.y), ha="center", va="center", fontsize=7)
    for label, field, style in CURVES:
        plane.plot(*getattr(trajectory, field)[:, :2].T, label=label, **style)
    plane.set_aspect("equal")
    plane.autoscale_view()
    plane.margins(0.03)
    plane.set_xlabel("x [m]")
    plane.set_ylabel("y [m]")
    plane.set_title(f"{title}: {len(trajectory.footprints) - 2} steps, z_c = {trajectory.zc} m")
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
