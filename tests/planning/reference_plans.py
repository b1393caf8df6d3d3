"""Reference planning problems and their recorded outputs, so that an optimization of the
planner can be checked to reproduce its results (footsteps, final posture, iterations).

``python tests/planning/reference_plans.py`` rewrites ``data/reference_plans.json`` from the
current code: run it only on a commit whose behaviour is the reference.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from locoman.planning import FootstepPlanner
from locoman.planning.replanner import Replanner
from locoman.robots import Robot
from locoman.tasks.obstacles import DiscObstacle

DATA = Path(__file__).parent / "data" / "reference_plans.json"
BALL = (2.0, 0.0, 0.10)  # [m], the ground ball of `locoman bench replan`

PROBLEMS: dict[str, dict[str, Any]] = {
    "ground ball 2 m": {"target": BALL},
    "side": {"target": (0.4, -1.0, 0.75)},
    "behind": {"target": (-1.2, 0.2, 0.75)},
    "in reach": {"target": (0.35, -0.2, 0.95)},
    "beyond an obstacle": {
        "target": (2.0, 0.0, 0.75),
        "obstacles": [DiscObstacle(1.0, 0.0, 0.17)],
    },
    "both hands": {"target": (1.2, 0.0, 0.9), "hand": "both"},
    "palm down": {"target": (1.0, 0.3, 0.8), "hand": "left", "orientation": "palm_down"},
    "left hand far left": {"target": (0.5, 1.5, 0.8), "hand": "left"},
}
"""Palm targets [m] and `FootstepPlanner.plan` keywords, by name."""

REPLANS = (  # (strategy, steps landed first, goal offset from the ball (x, y) [m])
    ("full", 0, (0.05, 0.0)),
    ("full", 0, (0.0, -0.2)),
    ("full", 1, (0.1, 0.1)),
    ("frozen", 0, (0.02, 0.0)),
    ("frozen", 0, (-0.1, 0.1)),
    ("frozen", 3, (0.05, -0.05)),
)


def summary(plan: Any) -> dict[str, Any]:
    """What a reference keeps of a plan: status, iterations, footsteps, final q."""
    return {
        "status": plan.status,
        "iterations": plan.iterations,
        "footsteps": [[f.x, f.y, f.yaw] for f in plan.footsteps],
        "sides": [f.side for f in plan.footsteps],
        "final_q": [float(v) for v in plan.final_q],
    }


def plan_problem(planner: FootstepPlanner, name: str) -> Any:
    """The plan of problem ``name``."""
    spec = dict(PROBLEMS[name])
    return planner.plan(np.array(spec.pop("target")), **spec)


def replan_sequence(planner: FootstepPlanner) -> list[dict[str, Any]]:
    """The plan of the ball, then each of `REPLANS` from it (fresh replanner each)."""
    plan = planner.plan(np.array(BALL))
    out = []
    for strategy, steps, (dx, dy) in REPLANS:
        replanner = Replanner(planner, plan, strategy=strategy)
        for f in plan.footsteps[2 : 2 + steps]:
            replanner.on_step_landed(f.side, (f.x, f.y, f.yaw))
        replanner.set_target(np.array(BALL) + np.array([dx, dy, 0.0]))
        result = replanner.replan()
        out.append({"status_replan": result.status, **summary(result.plan)})
    return out


def record() -> dict[str, Any]:
    """Every reference output of the current code."""
    planner = FootstepPlanner(Robot())
    return {
        "plans": {name: summary(plan_problem(planner, name)) for name in PROBLEMS},
        "replans": replan_sequence(planner),
    }


if __name__ == "__main__":
    DATA.write_text(json.dumps(record(), indent=1) + "\n")
    print(f"wrote {DATA}")
