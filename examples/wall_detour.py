"""Walk around a long wall to a ball hidden behind it (the paper's initial path extension).

1. The plain optimizer (Algorithm 1 from zero links) stalls with the footprints pressed
   against the wall: a local minimum.
2. The planner's default initial guess walks a grid path around the wall, and the optimizer
   refines it into a plan that reaches the ball.
3. The run: the ball is hidden at first (the robot heads for where it should be), the cameras
   see it from beyond the wall's end, and the ``frozen`` replanner corrects the footsteps
   online. Noisy perception, kinematic simulation by default (``sim="mujoco"`` for physics).

Run: ``python examples/wall_detour.py [SEED]`` (a seed places the wall and the ball at random
within the scenario's documented ranges).
"""

from __future__ import annotations

import sys

from locoman.planning import FootstepPlanner, Plan
from locoman.robots import Robot
from locoman.scenarios import RunResult, WallScenario, make_simulator, run


def plan_both_ways(robot: Robot, scenario: WallScenario) -> tuple[Plan, Plan]:
    """The plans to the ball's top from the optimizer alone and from the grid-path guess."""
    target, obstacles = scenario.first_guess(), scenario.obstacles()
    alone = FootstepPlanner(robot, initial_guess="none").plan(target, obstacles=obstacles)
    guided = FootstepPlanner(robot).plan(target, obstacles=obstacles)
    return alone, guided


def main(seed: int | None = None, sim: str = "kinematic") -> tuple[Plan, Plan, RunResult]:
    """Plan both ways, then run the scenario with noisy perception and frozen replanning."""
    robot = Robot()
    scenario = WallScenario() if seed is None else WallScenario.randomized(seed)
    alone, guided = plan_both_ways(robot, scenario)
    print(f"optimizer alone: {alone.status} ({alone.reason or 'no reason'})")
    print(f"grid-path guess: {guided.status}, {guided.steps} steps")
    simulator = make_simulator(sim, robot, scenario)
    result = run(scenario, simulator, sim_name=sim, perception="noisy", replan="frozen")
    print(
        f"run: success {result.success}, {len(result.footsteps_executed) - 2} steps, "
        f"palm {result.task_error * 1000:.1f} mm from the ball's top, "
        f"{len(result.replans) - 1} replans asked"
    )
    return alone, guided, result


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else None)
