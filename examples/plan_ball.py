"""Plan footsteps and the final posture for the right palm to reach a ball on the ground.

The robot starts at half-sitting at the origin; Algorithm 1 adds steps until the palm reaches
the target. Run: ``python examples/plan_ball.py [OUT_DIR]``; writes ``plan_ball.json`` and
``plan_ball.png``.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

from locoman.planning import DiscObstacle, FootstepPlanner
from locoman.robots import Robot
from locoman.viz import plot_plan


def main(out_dir: str = "out") -> Path:
    """Plan around a disc obstacle, print the footsteps, save JSON and plot; returns the JSON."""
    planner = FootstepPlanner(Robot())
    plan = planner.plan(
        np.array([2.0, 0.0, 0.10]), hand="right", obstacles=[DiscObstacle(1.0, 0.0, 0.3)]
    )
    print(f"{plan.status}: {len(plan.footsteps) - 2} steps in {plan.timing_ms:.0f} ms")
    for i, f in enumerate(plan.footsteps):
        print(f"  {i:2d} {f.side:5s} x={f.x:+.3f} y={f.y:+.3f} yaw={f.yaw:+.3f}")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    (out / "plan_ball.json").write_text(json.dumps(plan.to_dict(), indent=2))
    plot_plan(plan, out / "plan_ball.png")
    return out / "plan_ball.json"


if __name__ == "__main__":
    main(*sys.argv[1:])
