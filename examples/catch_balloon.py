"""Catch a falling balloon with both hands while a gust blows it sideways (the paper's IV-B).

The balloon is let go at rest 1.2 m ahead, 2.5 m high; it falls at about 0.2 m/s while a gust
(0.3 m/s to the left from 0.5 s, a counter-gust from 3 s, still air from 4.5 s) drifts it
0.33 m sideways. The robot perceives it at 10 Hz (``ideal``: its true position; ``camera``
for the stereo images), replans its footsteps as the estimate moves, and puts both palms where
it predicts the balloon comes down to 1 m (`LandingPredictor`); the catch is judged in the
simulated world.
Kinematic simulation by default (``sim="mujoco"`` for the physics).
Run: ``python examples/catch_balloon.py [OUT_DIR]``; writes ``catch_balloon.json`` and
``catch_balloon.png``.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from locoman.robots import Robot
from locoman.scenarios import BalloonScenario, RunResult, make_simulator, run
from locoman.viz.run_plot import plot_run


def main(out_dir: str = "out", sim: str = "kinematic") -> RunResult:
    """Run the balloon catch, print the replans and the catch, save JSON and plot."""
    gust = [(0.5, 0.0, 0.3), (3.0, 0.0, -0.2), (4.5, 0.0, 0.0)]  # (t [s], vx, vy [m/s])
    scenario = BalloonScenario(center=(1.2, 0.0, 2.5), wind=gust, catch_height=1.0)
    simulator = make_simulator(sim, Robot(), scenario)
    result = run(scenario, simulator, sim_name=sim, perception="ideal")
    for r in result.replans:
        print(f"  t={r.t:5.2f} s  {r.reason:12s} {r.ms:6.1f} ms")
    balloon = simulator.object_state("balloon").position
    print(
        f"success: {result.success} {result.reason}; balloon at {balloon.round(3).tolist()} m, "
        f"{result.measured.get('catch_error', float('nan')) * 1000:.1f} mm from the palms' "
        f"midpoint at "
        f"t = {result.measured.get('catch_time', float('nan')):.2f} s"
    )
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    (out / "catch_balloon.json").write_text(json.dumps(result.to_dict()))
    plot_run(result, out / "catch_balloon.png")
    return result


if __name__ == "__main__":
    main(*sys.argv[1:2])
