"""Top view of a footstep plan, in the spirit of the paper's figures 5 and 6.

Footprint rectangles (left blue, right red, numbered in walking order; the two current feet
outlined), the final support polygon with the CoM projection, the target, the obstacles, and
the virtual chain as it deployed over the iterations (faded from early to late).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import Circle, Polygon
from scipy.spatial import ConvexHull

from locoman.planning.plan import Plan
from locoman.robots import SoleGeometry
from locoman.tasks import DiscObstacle
from locoman.tasks.footprint import sole_corners, world_corners

COLOURS = {"left": "tab:blue", "right": "tab:red"}


def plot_plan(plan: Plan, path: str | Path, *, max_chains: int = 25) -> Path:
    """Draw ``plan`` from above and save it to ``path`` (PNG); returns the path.

    Args:
        plan: a plan from `locoman.planning.FootstepPlanner.plan`.
        path: output image file.
        max_chains: most intermediate chains drawn from the iteration history.
    """
    sole = SoleGeometry(plan.frames.sole_length, plan.frames.sole_width)
    local = sole_corners(sole)
    history = plan.history
    poses = np.array([[f.x, f.y, f.yaw] for f in plan.footsteps])
    points = [poses[:, :2], plan.target[None, :2], *(h[:, :2] for h in history)]
    for o in plan.obstacles:
        if isinstance(o, DiscObstacle):
            points.append(o.center[None] + o.radius * np.array([[1, 1], [-1, -1]]))
        else:
            points.append(o.vertices)
    pad = 0.4
    low, high = np.vstack(points).min(axis=0) - pad, np.vstack(points).max(axis=0) + pad
    span = high - low
    fig = Figure(figsize=(8, float(np.clip(7 * span[1] / span[0], 3.0, 9.0)) + 1.3), dpi=110)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(1, 1, 1)

    for o in plan.obstacles:
        if isinstance(o, DiscObstacle):
            ax.add_patch(Circle((o.x, o.y), o.radius, color="0.6", alpha=0.6))
        else:
            ax.add_patch(Polygon(o.vertices, closed=True, color="0.6", alpha=0.6))

    if history:
        picks = np.unique(
            np.linspace(0, len(history) - 1, min(max_chains, len(history))).astype(int)
        )
        for rank, i in enumerate(picks):
            chain = history[i]
            alpha = 0.08 + 0.45 * rank / max(len(picks) - 1, 1)
            ax.plot(chain[:, 0], chain[:, 1], "-o", color="0.35", alpha=alpha, ms=2.5, lw=0.8)

    for j, (f, pose) in enumerate(zip(plan.footsteps, poses, strict=True)):
        corners = world_corners(pose, local)
        current = j < 2
        ax.add_patch(
            Polygon(
                corners,
                closed=True,
                fill=not current,
                facecolor=COLOURS[f.side],
                edgecolor=COLOURS[f.side],
                alpha=0.35 if not current else 0.9,
                lw=1.5,
                ls="--" if current else "-",
            )
        )
        if not current:
            ax.text(
                pose[0], pose[1], str(j - 1), ha="center", va="center", fontsize=8, weight="bold"
            )

    if plan.reached:
        final = np.vstack([world_corners(p, local) for p in poses[-2:]])
        hull = final[ConvexHull(final).vertices]
        ax.add_patch(Polygon(hull, closed=True, fill=False, edgecolor="tab:green", lw=1.5, ls=":"))
        ax.plot(
            *plan.com[:2],
            "x",
            color="tab:green",
            ms=9,
            mew=2,
            label=f"CoM (margin {plan.com_margin * 100:.1f} cm)",
        )
    ax.plot(
        *plan.target[:2],
        "*",
        color="gold",
        mec="k",
        ms=16,
        label=f"target (z = {plan.target[2]:.2f} m)",
    )

    ax.plot([], [], "s", color=COLOURS["left"], alpha=0.5, label="left footprints")
    ax.plot([], [], "s", color=COLOURS["right"], alpha=0.5, label="right footprints")
    ax.plot([], [], "-o", color="0.35", alpha=0.4, ms=2.5, label="chain over the iterations")
    ax.set_aspect("equal")
    ax.set_xlim(low[0], high[0])
    ax.set_ylim(low[1], high[1])
    ax.grid(True, alpha=0.3)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    detail = (
        f"{plan.steps} steps, hand error {plan.hand_error * 1000:.2f} mm, "
        f"{plan.iterations} iterations, {plan.timing_ms:.0f} ms"
    )
    if not plan.reached:
        detail = plan.reason
    ax.set_title(
        f"{plan.hand} palm -> {np.round(plan.target, 2).tolist()}: {plan.status}\n{detail}",
        fontsize=10,
    )
    ax.legend(loc="best", fontsize=8)
    fig.tight_layout()
    out = Path(path)
    fig.savefig(out)
    return out
