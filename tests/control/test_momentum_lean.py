"""The angular momentum regulation (docs/control.md, docs/reliability.md class 3): weighted in
the posture level, it balances the swing leg (the wall's long strides) without making the arms
mirror a torso that leans back to look up (the balloon)."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest

from locoman.control import WholeBodyController
from locoman.control.hqp_law import LOOP_GAIN
from locoman.control.stack import StackLevel
from locoman.control.standing import standing_configuration
from locoman.robots import Robot
from locoman.scenarios.settings import ControlSettings
from locoman.walking import PatternGenerator, walk_footsteps

HIGH = np.array([1.2, 0.0, 2.5])  # the balloon's release point, 0.7 rad above the cameras
G = 9.81


@pytest.fixture(scope="module")
def robot() -> Robot:
    return Robot()


def _as_a_level(controller: WholeBodyController) -> None:
    """The session-4 stack: the momentum held at zero as its own level above the gaze."""
    momentum = controller._momentum
    momentum.weight = 1.0
    feet_com, waist, hand_gaze, posture = controller.levels
    rest = [task for task in posture.tasks if task is not momentum]
    controller.levels = [
        feet_com,
        waist,
        StackLevel("momentum", [momentum]),
        hand_gaze,
        StackLevel("posture", rest),
    ]


def _walk(
    robot: Robot,
    *,
    steps: int = 4,
    dx: float = 0.1,
    gaze: np.ndarray | None = None,
    momentum: bool = True,
    level: bool = False,
    loop_gain: float = LOOP_GAIN,
) -> dict:
    """Walk ``steps`` steps of ``dx`` [m] with the full stack (HQP law), the gaze on ``gaze``.

    Returns the torso's lean (most negative WAIST_P travel) [rad], the arms' smallest distance
    to a joint limit [rad] and largest rate [rad/s], the RMS of |L_xy| [kg m^2/s] and the 95th
    percentile of the ZMP shift its rate makes, |dL_xy/dt| / (m g) over 40 ms [m]."""
    zc = robot.description.walking.com_height
    left, right = robot.half_sitting_feet()
    q = standing_configuration(robot, robot.half_sitting(), com=np.array([0.0, 0.0, zc]))
    q0 = q.copy()
    generator = PatternGenerator(
        left, right, zc=zc, steps=walk_footsteps(left, right, steps, dx=dx)
    )
    controller = WholeBodyController(robot, hand="both", law="hqp", loop_gain=loop_gain)
    if level:
        _as_a_level(controller)
    controller.set_posture(q)
    controller.regulate_momentum(momentum)
    if gaze is not None:
        controller.set_gaze_target(gaze)
    arms = robot.group_v_indices("arms")  # v indices; q index of a revolute joint: + 1
    lower, upper = robot.lower_limits[arms - 6], robot.upper_limits[arms - 6]
    waist_p = robot.v_index("WAIST_P") + 1
    data = robot.model.createData()
    margin, rate, lean, momenta = np.inf, 0.0, 0.0, []
    while not generator.finished:
        controller.track(generator.sample())
        step = controller.step(q)
        q = step.q_des
        A = pin.computeCentroidalMap(robot.model, data, q)
        momenta.append(np.asarray(A[3:5]) @ step.v)
        joints = q[arms + 1]
        margin = min(margin, float(np.min(np.minimum(joints - lower, upper - joints))))
        rate = max(rate, float(np.max(np.abs(step.v[arms]))))
        lean = min(lean, float(q[waist_p] - q0[waist_p]))
        generator.tick()
    L = np.array(momenta)
    over = 8  # ticks: 40 ms
    shift = np.linalg.norm(L[over:] - L[:-over], axis=1) / (over * controller.dt) / (robot.mass * G)
    return {
        "lean": lean,
        "margin": margin,
        "rate": rate,
        "momentum": float(np.sqrt(np.mean(np.sum(L**2, axis=1)))),
        "shift": float(np.percentile(shift, 95)),
    }


def test_a_torso_leaning_back_to_look_up_keeps_the_arms_off_their_limits(robot):
    # Held at zero as a level above the gaze, the momentum made the arms mirror the lean, the
    # torso 6 times heavier: they ran onto their limits (the damper's last 0.035 rad) at
    # 4.2 rad/s and still air fell at 3.37 s.
    margin = ControlSettings().limit_margin  # the posture reference keeps this off the limits
    weighted = _walk(robot, gaze=HIGH)
    assert weighted["lean"] < -0.3  # the torso leans back to look up ...
    assert weighted["margin"] > margin  # ... and the arms keep off their limits
    # the old stack under the law of its time (the loop-gain bound, session 9, slows its arms
    # to 2 rad/s: the bound scales the posture below the near-singular momentum level)
    held = _walk(robot, gaze=HIGH, level=True, loop_gain=0.0)
    assert held["lean"] < -0.3 and held["margin"] < margin  # the old stack: onto the limits
    assert weighted["rate"] < 0.5 * held["rate"]


def test_the_arms_balance_the_swing_leg_of_a_long_stride(robot):
    # The wall's walk (strides of 0.3 m, turning) fell in MuJoCo at 10.39 s with the momentum
    # weighted at 1 kg m^2 (its rate shifted the ZMP by 12 mm, p95, on a 2 to 4 cm margin):
    # at 0.3 m strides here 8.2 mm before, the unregulated walk 70 mm.
    on = _walk(robot, steps=6, dx=0.3)
    off = _walk(robot, steps=6, dx=0.3, momentum=False)
    assert on["shift"] < 0.003  # [m]: a tenth of the walk's smallest ZMP margins
    assert on["momentum"] < 0.05 * off["momentum"]


def _switched_off(robot: Robot, at: int, ramp: float) -> tuple[np.ndarray, np.ndarray]:
    """Walk 4 steps of 0.2 m with the momentum regulated, and stop it at tick ``at`` over
    ``ramp`` [s]. Returns the momentum's weight in the stack each tick (0 once it is out) and
    the ZMP shift its rate makes each period, |dL_xy/dt| / (m g) [m]."""
    zc = robot.description.walking.com_height
    left, right = robot.half_sitting_feet()
    q = standing_configuration(robot, robot.half_sitting(), com=np.array([0.0, 0.0, zc]))
    generator = PatternGenerator(left, right, zc=zc, steps=walk_footsteps(left, right, 4, dx=0.2))
    controller = WholeBodyController(robot, hand="both", law="hqp")
    controller.set_posture(q)
    data = robot.model.createData()
    weights, momenta = [], []
    while not generator.finished:
        if len(weights) == at:
            controller.regulate_momentum(False, ramp=ramp)
        controller.track(generator.sample())
        step = controller.step(q)
        q = step.q_des
        momentum = controller._momentum
        weights.append(momentum.weight if momentum.enabled else 0.0)
        momenta.append(np.asarray(pin.computeCentroidalMap(robot.model, data, q)[3:5]) @ step.v)
        generator.tick()
    rate = np.linalg.norm(np.diff(np.array(momenta), axis=0), axis=1) / controller.dt
    return np.array(weights), rate / (robot.mass * G)


def test_the_momentum_fades_out_over_its_ramp_and_the_zmp_does_not_jump(robot):
    # Out at once, the posture level lost its rows in one period and the solution's
    # acceleration jumped: a ZMP shift of 1.07 m in one period mid-walk (a lift's return fell,
    # docs/reliability.md class 46). Ramped through its activation blend instead, the rows
    # asked for the last step's momentum until they left, with a jump of 0.45 to 0.90 m.
    rng = np.random.default_rng(46)
    dt = WholeBodyController(robot).dt
    for at, ramp in zip(rng.integers(300, 700, 2), rng.uniform(0.3, 1.5, 2), strict=True):
        at_once, jumped = _switched_off(robot, int(at), 0.0)
        assert at_once[at] == 0.0 and jumped[at - 1] > 0.5  # [m]: the jump of a step change
        weights, shift = _switched_off(robot, int(at), float(ramp))
        full, end = weights[0], int(at) + math.ceil(ramp / dt) + 1
        assert np.all(weights[:at] == full) and np.all(weights[end:] == 0.0)
        assert np.all(np.diff(weights) <= 0.0)  # smoothly down: the smooth step's slope
        assert np.max(-np.diff(weights)) <= full * 1.875 * dt / ramp * (1.0 + 1e-6)
        assert weights[int(at) + round(0.5 * ramp / dt)] == pytest.approx(0.5 * full, rel=0.02)
        window = slice(int(at) - 1, end + 100)  # the fade and 0.5 s after it
        walk = jumped.copy()
        walk[at - 2 : at + 3] = 0.0  # the walk unregulated, the jump left out
        assert np.max(shift[window]) <= 2.0 * np.max(walk[window])
