"""The foot wrenches and the ZMP are means over the physics steps of a control period: from
MuJoCo's per-body external forces, they agree with the per-contact forces averaged by hand."""

from __future__ import annotations

import mujoco
import numpy as np

from locoman.sim import MujocoSim


def test_the_zmp_and_foot_forces_are_the_period_means_of_the_contact_forces(
    robot, standing_sim: MujocoSim
) -> None:
    sim = standing_sim
    q = robot.half_sitting()
    sim.reset(q)
    sim.apply_force(sim.names.root, np.array([40.0, -25.0, 0.0]))  # the robot leans on its feet
    for _ in range(40):
        sim.step(q)
    reader, m, d = sim.contacts, sim.model, sim.data
    reader.begin_period()
    force, moment = np.zeros(3), np.zeros(3)  # about the world origin, summed over the steps
    steps = 7
    for _ in range(steps):
        mujoco.mj_step(m, d)
        reader.accumulate(d)
        contacts = reader.read(d)  # points and forces: this physics step's sole contacts
        force += contacts.forces.sum(axis=0)
        moment += np.cross(contacts.points, contacts.forces).sum(axis=0)
    sim.apply_force(sim.names.root, np.zeros(3))
    mean = reader.read(d)
    force, moment = force / steps, moment / steps
    zmp = np.array([-moment[1] / force[2], moment[0] / force[2]])
    assert mean.zmp is not None
    np.testing.assert_allclose(sum(mean.foot_forces.values()), force, atol=1e-6)
    np.testing.assert_allclose(mean.zmp[:2], zmp, atol=1e-8)
    # the push moves the ZMP off the CoM projection: the comparison is not between zeros
    assert abs(zmp[0] - robot.com(sim.q_measured())[0]) > 0.01


def test_foot_moments_are_about_the_sole_centres(robot, standing_sim: MujocoSim) -> None:
    """Standing still, each foot's moment about its sole centre is its force times the
    distance of its centre of pressure from that centre (zero vertical lever arm)."""
    sim = standing_sim
    q = robot.half_sitting()
    sim.reset(q)
    for _ in range(40):
        sim.step(q)
    contacts = sim.contact_snapshot()
    for side in ("left", "right"):
        centre = robot.frame_placement(robot.sole_frame(side), sim.q_measured()).translation
        f, n = contacts.foot_forces[side], contacts.foot_moments[side]
        cop = centre[:2] + np.array([-n[1], n[0]]) / f[2]
        assert f[2] > 250.0
        # the centre of pressure of a foot standing flat lies on its sole
        assert np.all(np.abs(cop - centre[:2]) < np.array([0.126, 0.05]))
