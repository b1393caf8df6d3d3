"""The posture's speed limit (`WholeBodyController.limit_posture_speed`, docs/reliability.md
class 83): a reach turns the momentum out and the posture to a final posture that can be
radians away; at ``gain * error`` the upper body's momentum rate moved the ZMP out of a
staggered stance in MuJoCo (the wall, seed 132 runs 15 and 31). Random far postures, standing,
the momentum out as in the reach: limited, the ZMP shift stays small."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from locoman.control import WholeBodyController
from locoman.control.standing import standing_configuration
from locoman.errors import InvalidInput
from locoman.robots import Robot
from locoman.scenarios.wall import REACH_POSTURE_SPEED
from locoman.walking import PatternGenerator, walk_footsteps

G = 9.81
UPPER_BODY = ("torso", "arms", "head")


@pytest.fixture(scope="module")
def robot() -> Robot:
    return Robot()


def _turn_to(robot: Robot, target: np.ndarray, speed: float | None) -> tuple[float, float]:
    """Stand, then turn the posture to ``target`` (nq,) for 1 s with the momentum out (as the
    reach does), the posture limited to ``speed`` [rad/s] (None: at its gain). Returns the
    largest ZMP shift the centroidal momentum's rate makes, |dL_xy/dt| / (m g) over 40 ms [m],
    and the largest norm of the upper body's rates [rad/s]."""
    zc = robot.description.walking.com_height
    left, right = robot.half_sitting_feet()
    q = standing_configuration(robot, robot.half_sitting(), com=np.array([0.0, 0.0, zc]))
    generator = PatternGenerator(left, right, zc=zc, steps=walk_footsteps(left, right, 0))
    controller = WholeBodyController(robot, law="hqp")
    controller.set_posture(q)
    controller.track(generator.sample())
    controller.regulate_momentum(False)
    controller.set_posture(target)
    controller.limit_posture_speed(speed)
    upper = np.concatenate([robot.group_v_indices(g) for g in UPPER_BODY])
    data = robot.model.createData()
    momenta, rate = [], 0.0
    for _ in range(200):
        step = controller.step(q)
        q = step.q_des
        A = pin.computeCentroidalMap(robot.model, data, q)
        momenta.append(np.asarray(A[3:5]) @ step.v)
        rate = max(rate, float(np.linalg.norm(step.v[upper])))
    L = np.array(momenta)
    over = 8  # ticks: 40 ms
    shift = np.linalg.norm(L[over:] - L[:-over], axis=1) / (over * controller.dt) / (robot.mass * G)
    return float(shift.max()), rate


def _far_postures(robot: Robot, count: int, seed: int) -> list[np.ndarray]:
    """``count`` postures (nq,): half-sitting with the upper body's joints drawn uniformly
    0.05 rad inside their limits (2.5 rad or more from half-sitting)."""
    rng = np.random.default_rng(seed)
    upper = np.concatenate([robot.group_v_indices(g) for g in UPPER_BODY]) + 1  # q indices
    lower, upper_limit = robot.lower_limits[upper - 7] + 0.05, robot.upper_limits[upper - 7] - 0.05
    half = robot.half_sitting()
    postures: list[np.ndarray] = []
    while len(postures) < count:
        q = half.copy()
        q[upper] = rng.uniform(lower, upper_limit)
        if np.linalg.norm(q[upper] - half[upper]) >= 2.5:
            postures.append(q)
    return postures


def test_a_far_posture_turned_to_at_the_limited_speed_keeps_the_zmp(robot):
    for target in _far_postures(robot, 3, seed=81):
        limited_shift, limited_rate = _turn_to(robot, target, REACH_POSTURE_SPEED)
        free_shift, free_rate = _turn_to(robot, target, None)
        assert limited_rate <= REACH_POSTURE_SPEED * 1.05  # standing, the levels above ask little
        assert limited_shift < 0.01  # [m]: a quarter of the run's 4 cm CoM margin
        assert free_rate > 2.0 * REACH_POSTURE_SPEED  # the class: at the gain, fast ...
        assert free_shift > 2.0 * limited_shift  # ... and the momentum's rate moves the ZMP


def test_the_posture_speed_is_checked_and_released(robot):
    controller = WholeBodyController(robot, law="hqp")
    for bad in (0.0, -1.0, float("nan")):
        with pytest.raises(InvalidInput, match="posture speed"):
            controller.limit_posture_speed(bad)
    controller.limit_posture_speed(1.0)
    assert controller._posture.max_rate == 1.0
    controller.limit_posture_speed(None)
    assert controller._posture.max_rate is None
