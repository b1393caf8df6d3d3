"""Falls are flagged within a bounded time; divergence is reported, never a hang."""

from __future__ import annotations

import functools
import math

import numpy as np
import pinocchio as pin
import pytest

from locoman.errors import InvalidInput, SimulationDiverged
from locoman.sim import ServoGains, SimParams
from locoman.sim.monitor import fall_reason


def _run_until_fallen(sim, q, *, seconds):
    while sim.time < seconds:
        status = sim.step(q)
        if status.fallen:
            return status
    return sim.status


def test_a_limp_robot_is_detected_as_fallen_within_2_s(robot, standing_sim):
    sim = standing_sim
    sim.reset()
    sim.set_servos(False)
    status = _run_until_fallen(sim, robot.half_sitting(), seconds=2.0)
    assert status.fallen and status.fall_time is not None and status.fall_time < 2.0
    assert status.fall_reason is not None
    # latched: still fallen later, cleared by reset (which also turns the servos back on)
    assert sim.step(robot.half_sitting()).fallen
    sim.reset()
    assert not sim.status.fallen and not sim.step(robot.half_sitting()).fallen


def test_a_pushed_robot_falls_and_is_detected(robot, standing_sim):
    sim = standing_sim
    sim.reset()
    q = robot.half_sitting()
    for _ in range(20):
        sim.step(q)
    sim.apply_force(sim.names.root, np.array([0.0, 400.0, 0.0]))
    for _ in range(40):  # 0.2 s
        sim.step(q)
    sim.apply_force(sim.names.root, np.zeros(3))
    status = _run_until_fallen(sim, q, seconds=4.0)
    assert status.fallen and status.fall_time < 4.0
    sim.reset()


def test_a_base_rotated_by_60_deg_is_fallen_at_the_first_step(robot, standing_sim):
    q = robot.half_sitting()
    q[2] += 0.2
    q[3:7] = pin.Quaternion(pin.rpy.rpyToMatrix(0.0, math.radians(60.0), 0.0)).coeffs()
    standing_sim.reset(q)
    status = standing_sim.step(robot.half_sitting())  # the controller means it upright
    assert status.fallen
    assert status.fall_reason == "base tilted 60 deg (limit 45)"
    standing_sim.reset()


def test_the_tilt_is_measured_from_the_commanded_base_orientation(robot, standing_sim):
    q = robot.half_sitting()
    q[2] += 0.2
    q[3:7] = pin.Quaternion(pin.rpy.rpyToMatrix(0.0, math.radians(50.0), 0.0)).coeffs()
    standing_sim.reset(q)
    assert not standing_sim.step(q).fallen  # bent over on purpose (a reach to the ground)
    commanded = q.copy()
    commanded[3:7] = pin.Quaternion(pin.rpy.rpyToMatrix(0.0, math.radians(-10.0), 0.0)).coeffs()
    status = standing_sim.step(commanded)
    assert status.fallen
    assert status.fall_reason == "base tilted 60 deg (limit 45)"
    standing_sim.reset()


def test_a_robot_lying_face_down_touches_the_ground_with_its_body(robot, standing_sim):
    q = robot.half_sitting()
    q[2] = 0.15  # the links' hulls: at 0.2 m only the wrists touch
    q[3:7] = pin.Quaternion(pin.rpy.rpyToMatrix(0.0, math.pi / 2, 0.0)).coeffs()
    standing_sim.reset(q)
    touches = standing_sim.contacts.ground_touches(standing_sim.data)
    assert {"L_KNEE_S_collision", "R_KNEE_S_collision"} <= set(touches)
    assert all(name.endswith("_collision") for name in touches)  # never a sole
    assert standing_sim.step(q).fallen
    standing_sim.reset()


def test_fall_reasons(standing_sim):
    reason = functools.partial(
        fall_reason, min_height=0.45, R_world_base=np.eye(3), params=standing_sim.params
    )
    assert reason(base_height=0.8, ground_touches=()) is None
    assert reason(base_height=0.3, ground_touches=()) == "base at 0.300 m, below 0.450 m"
    assert reason(base_height=0.8, ground_touches=("knee",)) == "knee touching the ground"


def test_the_fall_height_is_a_fraction_of_the_standing_height(robot, standing_sim):
    q = robot.half_sitting()
    q[2] *= 0.5  # base at half its standing height (the robot sinks into the floor)
    standing_sim.reset(q)
    reason = standing_sim.step(q).fall_reason
    assert reason is not None and reason.endswith(f"below {0.55 * robot.half_sitting()[2]:.3f} m")
    standing_sim.reset()


def test_absurd_gains_diverge_and_are_reported_every_step_until_reset(
    robot, make_sim, monkeypatch, tmp_path
):
    monkeypatch.chdir(tmp_path)  # MuJoCo logs its warnings to ./MUJOCO_LOG.TXT
    absurd = SimParams(servos={"default": ServoGains(kp=1e9, kv=0.0, armature=0.0)})
    sim = make_sim(params=absurd)
    q = robot.half_sitting()
    q[7:] += 0.05
    with pytest.raises(SimulationDiverged) as caught:
        while sim.time < 1.0:
            sim.step(q)
    assert caught.value.time < 1.0
    assert str(caught.value).startswith(f"simulation diverged at t = {caught.value.time:.3f} s")
    with pytest.raises(SimulationDiverged):
        sim.step(q)
    sim.reset()  # recoverable


def test_nan_commands_are_reported_as_divergence(robot, standing_sim):
    standing_sim.reset()
    q = robot.half_sitting()
    q[robot.q_index("R_KNEE")] = np.nan
    with pytest.raises(SimulationDiverged, match="non-finite command for R_KNEE"):
        standing_sim.step(q)
    with pytest.raises(SimulationDiverged, match="non-finite command for R_KNEE"):
        standing_sim.step(robot.half_sitting())
    standing_sim.reset()
    standing_sim.step(robot.half_sitting())


def test_a_nan_state_is_caught_through_mujoco_warnings(robot, standing_sim, monkeypatch, tmp_path):
    monkeypatch.chdir(tmp_path)  # MuJoCo logs its warnings to ./MUJOCO_LOG.TXT
    standing_sim.reset()
    standing_sim.data.qvel[10] = np.nan
    with pytest.raises(SimulationDiverged, match="MuJoCo warning BADQVEL"):
        standing_sim.step(robot.half_sitting())
    standing_sim.reset()


def test_commands_of_the_wrong_size_are_invalid_input(robot, standing_sim):
    with pytest.raises(InvalidInput, match=r"q_des must have shape \(39,\), got \(32,\)"):
        standing_sim.step(np.zeros(32))
    with pytest.raises(InvalidInput, match=r"qd_des must have shape \(38,\), got \(39,\)"):
        standing_sim.step(robot.half_sitting(), qd_des=np.zeros(39))
