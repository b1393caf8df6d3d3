"""Standing at half-sitting with the servos holding the posture: drift, contact forces, ZMP;
the measured state in Pinocchio's conventions."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
import pytest

from locoman.sim import MujocoSim, convex_hull


@dataclass
class StandingRun:
    max_drift: float  # [m]
    max_tilt: float  # [rad]
    fallen: bool
    zmp: np.ndarray
    com: np.ndarray
    polygon: np.ndarray
    foot_forces: dict[str, np.ndarray]
    in_contact: tuple[bool, bool]
    real_time_factor: float


@pytest.fixture(scope="module")
def standing(robot, standing_sim: MujocoSim) -> StandingRun:
    """10 s of simulated time at half-sitting."""
    sim = standing_sim
    q = robot.half_sitting()
    sim.reset(q)
    p0 = sim.base_position.copy()
    drift = tilt = 0.0
    fallen = False
    while sim.time < 10.0 - 1e-9:
        fallen |= sim.step(q).fallen
        drift = max(drift, float(np.linalg.norm(sim.base_position - p0)))
        tilt = max(tilt, sim.base_tilt)
    zmp = sim.zmp()
    assert zmp is not None
    return StandingRun(
        max_drift=drift,
        max_tilt=tilt,
        fallen=fallen,
        zmp=zmp,
        com=robot.com(sim.q_measured()),
        polygon=sim.support_polygon(),
        foot_forces=sim.foot_forces(),
        in_contact=(
            sim.contact_snapshot().in_contact("left"),
            sim.contact_snapshot().in_contact("right"),
        ),
        real_time_factor=sim.real_time_factor,
    )


def test_standing_for_10_s_moves_the_base_by_at_most_5_mm(standing):
    assert not standing.fallen
    assert standing.max_drift <= 0.005
    assert standing.max_tilt < 0.01
    assert standing.real_time_factor > 0.0


def test_the_feet_carry_the_weight_evenly(robot, standing):
    weight = robot.mass * 9.81
    left, right = standing.foot_forces["left"], standing.foot_forces["right"]
    assert left[2] + right[2] == pytest.approx(weight, rel=1e-3)
    assert left[2] == pytest.approx(weight / 2, rel=0.05)
    assert np.linalg.norm(left[:2] + right[:2]) < 1.0  # no net horizontal push
    assert standing.in_contact == (True, True)


def _inside(point: np.ndarray, polygon: np.ndarray, margin: float) -> bool:
    """Whether ``point`` lies at least ``margin`` inside the counter-clockwise ``polygon``."""
    for a, b in zip(polygon, np.roll(polygon, -1, axis=0), strict=True):
        edge = b - a
        normal = np.array([edge[1], -edge[0]]) / np.linalg.norm(edge)  # outward
        if np.dot(point - a, normal) > -margin:
            return False
    return True


def test_zmp_lies_between_the_feet_at_the_com_projection(robot, standing):
    sole = robot.description.sole
    polygon = standing.polygon
    # the support polygon spans both soles: 0.252 m long, from one outer edge to the other
    assert np.ptp(polygon[:, 0]) == pytest.approx(sole.length, abs=2e-3)
    assert np.ptp(polygon[:, 1]) == pytest.approx(0.192 + sole.width, abs=2e-3)
    assert _inside(standing.zmp[:2], polygon, margin=0.05)
    assert abs(standing.zmp[1]) < 0.01  # between the feet
    np.testing.assert_allclose(standing.zmp[:2], standing.com[:2], atol=0.01)


def test_convex_hull_is_counter_clockwise_without_inner_or_collinear_points():
    square = np.array([[0, 0], [1, 0], [1, 1], [0, 1], [0.5, 0.5], [0.5, 0], [1, 0.5]])
    hull = convex_hull(square)
    np.testing.assert_allclose(hull, [[0, 0], [1, 0], [1, 1], [0, 1]])
    assert convex_hull(np.array([[0, 0], [1, 1]])).shape == (2, 2)


def test_measured_velocity_is_the_base_twist_in_the_base_frame(robot, standing_sim):
    """Free flight without gravity or servos: q moves along pin.integrate(q, v dt)."""
    sim = standing_sim
    q = robot.half_sitting()
    q[2] += 1.0  # in the air
    q[3:7] = pin.Quaternion(pin.rpy.rpyToMatrix(0.3, -0.2, 1.2)).coeffs()
    v = np.zeros(robot.nv)
    v[:6] = [0.4, -0.3, 0.2, 0.5, -0.4, 0.3]
    gravity = sim.model.opt.gravity.copy()
    try:
        sim.model.opt.gravity[:] = 0.0
        sim.reset(q, v=v)
        np.testing.assert_allclose(sim.q_measured(), q, atol=1e-12)
        np.testing.assert_allclose(sim.v_measured(), v, atol=1e-12)
        sim.set_servos(False)
        sim.step(q)
        expected = robot.integrate(q, v * sim.time)
        error = robot.difference(expected, sim.q_measured())
        assert np.abs(error[:6]).max() < 2e-4
    finally:
        sim.model.opt.gravity[:] = gravity
        sim.reset()
