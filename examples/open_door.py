"""Walk to a door, grasp its handle and pull it open by walking backwards.

The door stands 1.5 m ahead; the robot plans its footsteps and final posture to the handle,
walks, grasps it, then opens the door in steps, the hand on the handle's arc while the feet
step back. Success is the hinge angle measured in the simulated world (at least 45 degrees).
Kinematic simulation by default (``sim="mujoco"`` for the physics).
Run: ``python examples/open_door.py [SEED]`` (a seed places the door at random within the
scenario's documented ranges).
"""

from __future__ import annotations

import sys

from locoman.robots import Robot
from locoman.scenarios import DoorScenario, RunResult, make_simulator, run


def main(seed: int | None = None, sim: str = "kinematic") -> RunResult:
    """Run the door scenario (the default door, or one placed by ``seed``) and print it."""
    scenario = DoorScenario() if seed is None else DoorScenario.randomized(seed)
    simulator = make_simulator(sim, Robot(), scenario)
    result = run(scenario, simulator, sim_name=sim)
    angle = result.measured.get("door_angle_deg", 0.0)
    print(
        f"success: {result.success}, door open {angle:.1f} deg, "
        f"{len(result.footsteps_executed) - 2} steps, {len(result.replans)} plans"
    )
    return result


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else None)
