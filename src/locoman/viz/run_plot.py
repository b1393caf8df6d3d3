"""Plot of a scenario run: footprints, CoM and ZMP (reference and achieved) in the plane and
over time, the ZMP's margin in the support polygon and the hand's error."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.patches import Circle, Polygon

from locoman.robots import SoleGeometry, load_description
from locoman.scenarios.result import RunResult
from locoman.tasks import DiscObstacle, Obstacle
from locoman.viz.footprints import SIDE_COLORS, draw_footprints, plane_figure, sole_corners

# label, Trace field, columns, line style
CURVES: tuple[tuple[str, str, dict[str, Any]], ...] = (
    ("CoM reference", "com_ref", {"color": "0.55", "linewidth": 3.0, "alpha": 0.6}),
    ("CoM (robot)", "com", {"color": "k", "linewidth": 1.2}),
    ("ZMP reference", "zmp_ref", {"color": "tab:green", "linewidth": 1.0}),
    ("ZMP (multibody)", "zmp", {"color": "tab:orange", "linestyle": ":", "linewidth": 1.4}),
)


def plot_run(
    result: RunResult,
    path: str | Path,
    *,
    sole: SoleGeometry | None = None,
    obstacles: Sequence[Obstacle] | None = None,
) -> None:
    """Save a PNG of ``result`` to ``path``: above, the executed footprints (``sole``
    rectangles, the default robot's when None; the starting feet dashed, the steps numbered),
    the CoM and ZMP curves in the plane and the grasp point; below, x and y over time (single
    support shaded in the stance foot's colour), and the ZMP margin inside the support polygon
    with the hand's error. The ground ``obstacles`` the planner kept the footprints off are
    shaded (by default the run's, `RunResult.obstacles`: e.g. the wall scenario's wall grown by
    its body clearance)."""
    trace = result.trace
    if obstacles is None:
        obstacles = result.obstacles
    sole = load_description().sole if sole is None else sole
    soles = sole_corners(result.footsteps_executed, length=sole.length, width=sole.width)
    points = np.vstack([*soles, result.grasp_point[None, :2]])
    figure, grid, plane = plane_figure(points, min_height=1.8)
    _obstacles(plane, obstacles)
    draw_footprints(plane, result.footsteps_executed, soles)
    for label, field, style in CURVES:
        plane.plot(*getattr(trace, field)[:, :2].T, label=label, **style)
    plane.plot(*result.grasp_point[:2], "x", color="tab:red", markersize=9, label="grasp point")
    plane.set_aspect("equal")
    plane.update_datalim(points)
    plane.autoscale_view()
    plane.margins(0.03)
    plane.set_xlabel("x [m]")
    plane.set_ylabel("y [m]")
    outcome = "success" if result.success else f"failure: {result.reason}"
    plane.set_title(
        f"{result.scenario} ({result.sim}, {result.law} law): {outcome}; "
        f"{len(result.footsteps_executed) - 2} steps, hand {result.task_error * 1000:.1f} mm "
        "from the grasp point",
        fontsize=10,
    )
    plane.legend(loc="center left", bbox_to_anchor=(1.0, 0.5), fontsize=8)

    for column, name in enumerate("xy"):
        panel = figure.add_subplot(grid[1, column])
        _shade(panel, trace.t, trace.support)
        for label, field, style in CURVES:
            panel.plot(trace.t, getattr(trace, field)[:, column], label=label, **style)
        panel.set_xlabel("t [s]")
        panel.set_ylabel(f"{name} [m]")
        panel.set_title(f"{name} over time (shaded: single support)", fontsize=9)
    _margins(figure.add_subplot(grid[1, 2]), result)
    figure.savefig(path, dpi=110)


def _obstacles(plane: Axes, obstacles: Sequence[Obstacle]) -> None:
    """The ground obstacles, shaded grey (one legend entry)."""
    for i, o in enumerate(obstacles):
        style: dict[str, Any] = {
            "color": "0.6",
            "alpha": 0.5,
            "label": "obstacle" if i == 0 else None,
        }
        if isinstance(o, DiscObstacle):
            plane.add_patch(Circle((o.x, o.y), o.radius, **style))
        else:
            plane.add_patch(Polygon(o.vertices, closed=True, **style))
        plane.update_datalim(o.vertices if not isinstance(o, DiscObstacle) else [o.center])


def _margins(panel: Axes, result: RunResult) -> None:
    """The ZMP margin [cm] and, on a log axis, the hand's error [m] over time."""
    trace = result.trace
    _shade(panel, trace.t, trace.support)
    panel.plot(trace.t, 100.0 * trace.zmp_margin, color="tab:orange", label="ZMP margin")
    panel.axhline(0.0, color="tab:red", linewidth=0.8)
    panel.set_xlabel("t [s]")
    panel.set_ylabel("ZMP margin in the support polygon [cm]", fontsize=8)
    hand = panel.twinx()
    error = np.where(np.isfinite(trace.hand_error), trace.hand_error, np.nan)
    hand.semilogy(trace.t, error, color="tab:purple", label="hand error")
    hand.set_ylabel("palm to target [m]", fontsize=8)
    if result.hand_activation is not None:
        hand.axvline(result.hand_activation.time, color="tab:purple", linestyle="--")
    panel.set_title("balance and reach (dashed: hand task enters)", fontsize=9)
    lines = panel.get_lines()[:1] + hand.get_lines()[:1]
    panel.legend(lines, [str(line.get_label()) for line in lines], loc="center left", fontsize=8)


def _shade(panel: Axes, t: np.ndarray, support: list[str]) -> None:
    """Bands in the stance foot's colour over the single-support phases."""
    start = 0
    for i in range(1, len(support) + 1):
        if i == len(support) or support[i] != support[start]:
            if support[start] != "double":
                color = (*SIDE_COLORS[support[start]], 0.12)
                panel.axvspan(t[start], t[min(i, len(t) - 1)], color=color, linewidth=0)
            start = i
