"""``summary.png``: where a sweep fails. Left, the grasp points of the runs seen from above
(the robot starts at the origin facing +x), coloured by status, with the ball's rolls as
arrows; right, the failures by reason."""

from __future__ import annotations

from pathlib import Path
from typing import Any

COLOURS = {
    "success": "tab:green",
    "failure": "tab:orange",
    "fell": "tab:red",
    "crashed": "black",
    "timeout": "tab:purple",
}


def plot_summary(rows: list[dict[str, Any]], summary: dict[str, Any], path: Path) -> None:
    """Draw the runs ``rows`` and the failure classes of ``summary`` into ``path`` (PNG)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (top, bars) = plt.subplots(1, 2, figsize=(12, 5), width_ratios=(1, 1.2))
    for status, colour in COLOURS.items():
        points = [r for r in rows if r["status"] == status and r.get("grasp_point")]
        if points:
            xs = [r["grasp_point"][0] for r in points]
            ys = [r["grasp_point"][1] for r in points]
            top.scatter(xs, ys, s=18, c=colour, label=f"{status} ({len(points)})")
        for r in points:
            move = r["config"].get("move")
            if move:  # the ball rolled from where it was to the grasp point
                x, y = r["grasp_point"][0], r["grasp_point"][1]
                top.annotate(
                    "",
                    (x, y),
                    (x - move[0], y - move[1]),
                    arrowprops={"arrowstyle": "->", "color": colour, "alpha": 0.4, "lw": 0.8},
                )
    top.plot([0], [0], marker=">", color="tab:blue", markersize=10, label="robot start")
    top.set(xlabel="x [m]", ylabel="y [m]", title="grasp points at the end, by outcome")
    top.set_aspect("equal", adjustable="datalim")
    top.grid(alpha=0.3)
    top.legend(fontsize=8)
    reasons = summary["failures_by_reason"]
    if reasons:
        labels = [_short(reason) for reason in reasons]
        bars.barh(range(len(reasons)), list(reasons.values()), color="tab:red")
        bars.set_yticks(range(len(reasons)), labels, fontsize=7)
        bars.invert_yaxis()
    else:
        bars.text(0.5, 0.5, "no failure", ha="center", va="center", transform=bars.transAxes)
    bars.set(
        xlabel="runs",
        title=f"failures: {summary['runs'] - summary['succeeded']} of {summary['runs']}",
    )
    fig.suptitle(
        f"sweep of {summary['scenario']} ({summary['sim']}): "
        f"{summary['succeeded']}/{summary['runs']} succeeded"
    )
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _short(reason: str, width: int = 60) -> str:
    return reason if len(reason) <= width else reason[: width - 1] + "…"
