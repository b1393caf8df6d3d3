"""Catch rate versus a steady wind: the balloon let go at its default point, a steady wind from
t = 0 in four directions per speed, kinematic simulation, ideal perception (the table of
docs/reliability.md, "Session 7"). The run's envelope check (`check_for`) is skipped, so winds
that blow the balloon out of reach are run too; ``in_reach`` says what `catchable` derives.

    python examples/balloon_winds.py 0.07 0.2 0.4 0.6 0.8 1.0   # speeds [m/s]; one JSON line a run
"""

import json
import math
import sys

from locoman.robots import Robot
from locoman.scenarios import BalloonScenario, make_simulator, run
from locoman.scenarios.catchable import Walker, out_of_reach, reach_of

DIRECTIONS = {"away": 0.0, "left": math.pi / 2, "toward": math.pi, "right": -math.pi / 2}


def main(speeds: list[float], directions: tuple[str, ...] = tuple(DIRECTIONS)) -> list[dict]:
    """One row per speed [m/s] and direction (printed as a JSON line as it finishes)."""
    robot = Robot()
    walker = Walker.of(robot, reach_of(robot))
    rows = []
    for speed in speeds:
        for name in directions:
            heading = DIRECTIONS[name]
            vx, vy = (round(speed * f(heading), 4) for f in (math.cos, math.sin))
            scenario = BalloonScenario(wind=[(0.0, vx, vy)])
            in_reach = out_of_reach(walker, scenario.balloon, scenario.wind, 1.0) is None
            sim = make_simulator("kinematic", robot, scenario)
            result = run(scenario, sim, sim_name="kinematic")
            row = {
                "speed": speed,
                "direction": name,
                "in_reach": in_reach,
                "success": result.success,
                "fell": result.fell,
                "error": round(result.task_error, 3),
                "reason": result.reason,
            }
            print(json.dumps(row), flush=True)
            rows.append(row)
    return rows


if __name__ == "__main__":
    main([float(v) for v in sys.argv[1:]])
