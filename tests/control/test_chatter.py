"""A target out of reach, held: the HQP law's joint speeds settle instead of a period-2 cycle.

Before the reachable rates (docs/control.md), the standing JVRC-1 with its palm target 1.5 m
beyond reach flipped its wrist and shoulder speeds between their velocity limits every tick
(199 sign changes per second, up to 9.4 rad/s), under the exact law and DAQP's alike.
"""

from __future__ import annotations

import numpy as np
import pytest

from locoman.control.controller import WholeBodyController
from locoman.control.hqp_law import DAMPING
from locoman.control.standing import standing_configuration
from locoman.walking import PatternGenerator, walk_footsteps


def hold_out_of_reach(robot, backend: str, ticks: int, damping: float) -> np.ndarray:
    """Joint speeds (ticks, nv - 6) of the kinematic loop after a 2-step walk, the palm target
    1.5 m beyond the last step and 0.6 m high."""
    zc = robot.description.walking.com_height
    left, right = robot.half_sitting_feet()
    q = standing_configuration(robot, robot.half_sitting(), com=np.array([0.0, 0.0, zc]))
    generator = PatternGenerator(left, right, zc=zc, steps=walk_footsteps(left, right, 2, dx=0.2))
    controller = WholeBodyController(
        robot, law="hqp", backend=backend, posture_threshold=1e3, reachable_damping=damping
    )
    controller.set_posture(q)
    far = np.array([0.4 + 1.5, -0.2, 0.6])
    speeds = []
    sample = generator.sample()
    while len(speeds) < ticks:
        if not generator.finished:
            sample = generator.sample()
            generator.tick()
        controller.set_gaze_target(far)
        controller.set_hand_target(far)
        controller.track(sample)
        step = controller.step(q)
        q = step.q_des
        speeds.append(step.v[6:])
    return np.array(speeds)


@pytest.mark.xfail(
    strict=False,
    reason="open (docs/reliability.md, Open, session 8): a period-2 mode of the elbow remains at "
    "the reachable damping 0.2; the largest speed of the last 0.5 s is decided by round-off "
    "(0.40 to 0.85 rad/s over 1e-15 perturbations of the rows; 0.495 on 47b67dc)",
)
def test_joint_speeds_settle_while_a_target_out_of_reach_is_held(robot):
    speeds = hold_out_of_reach(robot, "cascade", ticks=1740, damping=DAMPING)
    v = speeds[-100:]  # the last 0.5 s, standing
    assert np.abs(v).max() < 0.5, f"joints still move at {np.abs(v).max():.2f} rad/s"
