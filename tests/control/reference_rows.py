"""The stack's rows recorded on random configurations, to compare the controller's tick with
its saved output.

``data/reference_rows.npz`` holds, for each case, every level's ``J`` and ``rate`` and every
task's error, as computed by the tick of commit 08846f0 (before the tick was made cheaper):
random configurations (`configurations.random_q`), random targets moving at
random rates, random previous steps, activations below 1 on the posture, gaze and momentum,
the three hand orientations and both hands. ``python tests/control/reference_rows.py``
rewrites it (only to record a deliberate change). Rewritten in session 6 for the momentum rows
in the posture level (weighted ``m / momentum_inertia``, docs/reliability.md class 3): before,
the cases with full activations reproduced 08846f0's rows exactly, its posture level being
the old posture rows stacked on the old momentum level's rows times that weight.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from locoman.control.controller import WholeBodyController
from locoman.control.state import robot_state
from locoman.robots import Robot
from locoman.walking import Footstep, PatternGenerator, walk_footsteps
from tests.control.configurations import random_q

DATA = Path(__file__).parent / "data" / "reference_rows.npz"
CASES = 8  # random configurations
ORIENTATIONS = (None, "palm_down", "rotation")


def _controller(robot: Robot, case: int) -> WholeBodyController:
    """A controller aimed at random targets: a walk sample mid-swing (feet and CoM moving),
    a turning waist, a hand and gaze target, a posture moving at a random rate."""
    rng = np.random.default_rng(100 + case)
    hand = "both" if case == CASES - 1 else "right"
    controller = WholeBodyController(robot, hand=hand, law="projected", posture_threshold=1e3)
    left, right = Footstep("left", 0.0, 0.095), Footstep("right", 0.0, -0.095)
    steps = walk_footsteps(left, right, 4, dx=0.2, dyaw=0.2)
    generator = PatternGenerator(left, right, zc=0.78, steps=steps)
    for _ in range(int(rng.integers(300, 900))):
        generator.tick()
    sample = generator.sample()
    waist = None
    if case % 2:
        waist = (pin.exp3(rng.normal(0.0, 0.3, 3)), rng.normal(0.0, 0.5, 3))
    controller.track(sample, waist=waist)
    target = np.array([0.35, -0.2, 0.75]) + rng.normal(0.0, 0.1, 3)
    orientation = ORIENTATIONS[case % 3] if hand == "right" else None
    if orientation == "rotation":
        orientation = pin.exp3(rng.normal(0.0, 0.5, 3))
    controller.set_hand_target(target, orientation=orientation)
    controller.set_gaze_target(target + rng.normal(0.0, 0.2, 3))
    q_ref = random_q(robot, 200 + case)
    controller.set_posture(q_ref)
    controller.move_posture(q_ref, rng.normal(0.0, 0.3, robot.nv - 6))
    return controller


def rows(robot: Robot, case: int, *, compiled: bool = False) -> dict[str, NDArray[np.float64]]:
    """The levels' rows and the tasks' errors of case ``case``, under ``case/...`` keys, by
    the tasks' classes (`StackLevel.rows`) or by the controller's `CompiledRows`."""
    rng = np.random.default_rng(300 + case)
    controller = _controller(robot, case)
    q = random_q(robot, case)
    state = robot_state(robot, q)
    v_prev = rng.normal(0.0, 0.5, robot.nv)
    partial = case % 2 == 0  # activations below 1 on even cases
    for level in controller.levels:
        for entry in level.tasks:
            entry.enabled = True
            entry.activation = float(rng.uniform(0.1, 0.9)) if partial else 1.0
    out: dict[str, NDArray[np.float64]] = {f"{case}/q": q, f"{case}/v_prev": v_prev}
    levels = controller.levels
    if compiled:
        assert controller.compiled is not None, "the controller has no compiled rows"
        computed = controller.compiled.rows(state, v_prev)
    else:
        computed = [level.rows(state, v_prev) for level in levels]
    for level, level_rows in zip(levels, computed, strict=True):
        out[f"{case}/{level.name}/J"] = np.array(level_rows.J)
        out[f"{case}/{level.name}/rate"] = np.array(level_rows.rate)
        for entry in level.tasks:
            out[f"{case}/{level.name}/{entry.name}/error"] = np.array(entry.error)
    return out


def arrays(*, compiled: bool = False) -> dict[str, NDArray[np.float64]]:
    """Every case's arrays (`rows`)."""
    robot = Robot()
    out: dict[str, NDArray[np.float64]] = {}
    for case in range(CASES):
        out |= rows(robot, case, compiled=compiled)
    return out


if __name__ == "__main__":
    np.savez_compressed(DATA, **arrays())
    print(f"wrote {DATA}")
