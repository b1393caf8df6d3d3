"""The kinematic simulator: the commanded configuration is the state; ZMP from the motion."""

import numpy as np
import pytest

from locoman.constants import GRAVITY
from locoman.errors import InvalidInput, UnknownChoice
from locoman.sim import Ball
from locoman.sim.kinematic import KinematicSim
from locoman.sim.mujoco_sim import MujocoSim
from locoman.sim.protocol import Simulator


def test_both_simulators_offer_the_protocol(robot):
    sims: list[type[Simulator]] = [KinematicSim, MujocoSim]  # checked by mypy as well
    for cls in sims:
        for name in ("reset", "step", "q_measured", "zmp", "support_polygon", "grasp"):
            assert callable(getattr(cls, name))


def test_standing_still_the_zmp_is_the_com_projection(robot):
    sim = KinematicSim(robot)
    q = robot.half_sitting()
    assert sim.zmp() is None
    for _ in range(3):
        status = sim.step(q)
    np.testing.assert_allclose(sim.zmp()[:2], robot.com(q)[:2], atol=1e-9)
    polygon = sim.support_polygon()
    assert len(polygon) == 4  # the hull of the two soles
    np.testing.assert_allclose(np.ptp(polygon, axis=0), [0.252, 0.292], atol=1e-6)
    assert not status.fallen and sim.time == pytest.approx(0.015)
    np.testing.assert_allclose(sim.q_measured(), q)
    np.testing.assert_allclose(sim.v_measured(), 0.0)


def test_the_zmp_of_an_accelerating_body_leads_the_com(robot):
    """The whole robot translating with acceleration a: p = c - c_z a / g (no rotation)."""
    sim = KinematicSim(robot)
    q0 = robot.half_sitting()
    sim.reset(q0)
    a, dt = 0.5, sim.dt
    for k in range(1, 20):
        q = q0.copy()
        q[0] += 0.5 * a * (k * dt) ** 2
        sim.step(q)
        previous = q0.copy()
        previous[0] += 0.5 * a * ((k - 1) * dt) ** 2
        c = robot.com(previous)
        if k >= 2:  # from the second step on, both momenta of the difference are known
            expected = c[0] - c[2] * a / GRAVITY
            assert sim.zmp()[0] == pytest.approx(expected, abs=1e-9)
            assert sim.zmp()[1] == pytest.approx(c[1], abs=1e-9)
    np.testing.assert_allclose(sim.v_measured()[0], a * 19 * dt - 0.5 * a * dt, atol=1e-12)


def test_a_motion_that_would_tip_the_robot_is_a_fall(robot):
    sim = KinematicSim(robot)
    q = robot.half_sitting()
    sim.step(q)
    q2 = q.copy()
    q2[0] -= 0.01  # 0.4 m/s in 5 ms, then still: a huge deceleration
    sim.step(q2)
    status = sim.step(q2)
    assert status.fallen and "outside the support polygon" in status.fall_reason
    q3 = q.copy()
    q3[2] += 0.1  # lifted: no sole on the ground
    sim.reset(q)
    sim.step(q3)
    assert sim.step(q3).fall_reason == "no sole on the ground"


def test_grasp_moves_the_ball_with_the_palm(robot):
    q = robot.half_sitting()
    palm = robot.frame_placement("right_palm", q).translation
    ball = Ball(position=tuple(palm + np.array([0.0, 0.0, -0.11])), radius=0.1)
    sim = KinematicSim(robot, [ball, Ball(name="far", position=(3.0, 0.0, 0.1))])
    sim.reset(q)
    assert sim.grasp_distance("right", "ball") == pytest.approx(0.01)
    assert not sim.grasp("right", "far")
    assert sim.grasp("right", "ball") and sim.held("right") == "ball"
    q2 = q.copy()
    q2[0] += 0.002
    sim.step(q2)
    np.testing.assert_allclose(sim.object_state("ball").position[0], palm[0] + 0.002, atol=1e-9)
    assert sim.object_state("ball").velocity[0] == pytest.approx(0.4)
    assert sim.release("right") == "ball" and sim.held("right") is None
    with pytest.raises(UnknownChoice, match="unknown object 'cube'"):
        sim.object_state("cube")
    with pytest.raises(InvalidInput, match="q_des must have shape"):
        sim.step(q[:10])
