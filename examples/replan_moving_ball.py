"""Walk to a ball that rolls away during the walk, replanning the footsteps while walking.

The ball starts at (2, 0) m and rolls 0.3 m sideways from t = 3 s; the robot perceives it at
10 Hz (``noisy``: the stereo noise model, filtered), replans on every landed step and whenever
the estimate moved enough (``frozen``: only the footprints move, the paper's Table II), and
reaches it. Kinematic simulation by default (``sim="mujoco"`` for the physics).
Run: ``python examples/replan_moving_ball.py [OUT_DIR]``; writes ``replan_moving_ball.json``
and ``replan_moving_ball.png``.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from locoman.scenarios import RunResult, run_scenario
from locoman.viz.run_plot import plot_run


def main(out_dir: str = "out", sim: str = "kinematic") -> RunResult:
    """Run the moving-ball scenario, print the replans, save JSON and plot."""
    result = run_scenario(
        "ball", sim=sim, perception="noisy", replan="frozen", move=(0.0, 0.3), move_at=3.0
    )
    print(f"success: {result.success}, palm {result.task_error * 1000:.1f} mm from the ball")
    for r in result.replans:
        state = "applied" if r.accepted else "kept the running plan"
        print(f"  t={r.t:5.2f} s  {r.reason:12s} {r.ms:6.1f} ms  {state}")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    (out / "replan_moving_ball.json").write_text(json.dumps(result.to_dict()))
    plot_run(result, out / "replan_moving_ball.png")
    return result


if __name__ == "__main__":
    main(*sys.argv[1:2])
