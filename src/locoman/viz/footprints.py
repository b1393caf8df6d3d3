"""Footprints in the plane, shared by the walk and run plots."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Protocol

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.gridspec import GridSpec
from matplotlib.patches import Polygon

from locoman.geometry import rot2

SIDE_COLORS = {"left": (0.15, 0.45, 1.0), "right": (1.0, 0.25, 0.2)}


class Footprint(Protocol):
    """Anything with a side and the pose (x, y, yaw) of a sole centre [m, m, rad]."""

    @property
    def side(self) -> str: ...
    @property
    def x(self) -> float: ...
    @property
    def y(self) -> float: ...
    @property
    def yaw(self) -> float: ...


def sole_corners(footprints: Sequence[Footprint], *, length: float, width: float) -> list[Any]:
    """(4, 2) corners of each sole rectangle (length x width [m]) in the world plane."""
    half = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]]) * [length / 2, width / 2]
    return [half @ rot2(f.yaw).T + [f.x, f.y] for f in footprints]


def plane_figure(points: np.ndarray, *, min_height: float) -> tuple[Figure, GridSpec, Axes]:
    """A figure with a full-width plane panel sized to ``points`` (n, 2) [m] above a row of
    three panels; returns (figure, grid, plane)."""
    extent = np.ptp(points, axis=0)
    plane_height = float(np.clip(10.0 * extent[1] / max(extent[0], 1e-9), min_height, 5.0))
    figure = Figure(figsize=(12, plane_height + 4.6), layout="constrained")
    grid = figure.add_gridspec(2, 3, height_ratios=(plane_height + 0.8, 3.8))
    return figure, grid, figure.add_subplot(grid[0, :])


def draw_footprints(plane: Axes, footprints: Sequence[Footprint], corners: list[Any]) -> None:
    """The sole rectangles: the two starting feet dashed, the steps numbered from 1."""
    for i, (step, rectangle) in enumerate(zip(footprints, corners, strict=True)):
        start = i < 2
        plane.add_patch(
            Polygon(
                rectangle,
                closed=True,
                facecolor=(*SIDE_COLORS[step.side], 0.08 if start else 0.18),
                edgecolor=SIDE_COLORS[step.side],
                linestyle="--" if start else "-",
                linewidth=1.0,
            )
        )
        if not start:
            plane.annotate(str(i - 1), (step.x, step.y), ha="center", va="center", fontsize=7)
