"""The self-collision broad phase: the bounding-sphere filter keeps every pair the capsule test
keeps, and the world-frame Jacobian rows equal the rows from each body's joint Jacobian."""

import numpy as np
import pinocchio as pin
import pytest

from locoman.planning.augmented import AugmentedRobot
from locoman.planning.chain import FootstepChain
from locoman.tasks import SelfCollisionTask
from locoman.tasks.capsules import segment_distances


@pytest.fixture(scope="module")
def task(robot):
    return SelfCollisionTask(robot)


def _random_states(robot, count, seed=0):
    chain = FootstepChain(
        support=np.zeros(3), other=np.array([0.0, -0.19, 0.0]), support_side="left"
    )
    aug = AugmentedRobot(robot, chain)
    rng = np.random.default_rng(seed)
    for _ in range(count):
        q = robot.half_sitting().copy()
        q[7:] = np.clip(
            q[7:] + rng.normal(0, 0.6, robot.nq - 7), robot.lower_limits, robot.upper_limits
        )
        yield aug.state(q, np.zeros(0))


def _capsule_pairs(task):
    """The pairs closer than ``activation`` by their capsules, every pair tested (no spheres)."""
    data = task.robot.data
    ends = [
        [data.oMi[int(j)].act(task.capsule_a[b]), data.oMi[int(j)].act(task.capsule_b[b])]
        for b, j in enumerate(task.joints)
    ]
    ends = np.array(ends)
    i, j = task.pairs[:, 0], task.pairs[:, 1]
    gap = segment_distances(ends[i, 0], ends[i, 1], ends[j, 0], ends[j, 1])
    gap -= task.capsule_radius[i] + task.capsule_radius[j]
    return task.pairs[gap < task.activation]


def test_sphere_filter_keeps_every_capsule_pair(robot, task):
    kept = 0
    for _ in _random_states(robot, 100):
        want = _capsule_pairs(task)
        np.testing.assert_array_equal(task.active_pairs(), want)
        kept += len(want)
    assert kept > 100  # the random postures bring bodies together


def test_rows_equal_the_joint_jacobian_rows(robot, task):
    frame = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    for state in _random_states(robot, 30, seed=1):
        values, J, pairs = task._rows(state)
        bodies = task._bodies()
        for r, (a, b) in enumerate(pairs.tolist()):
            d, p1, p2, n = task._distance(a, b, bodies)
            assert d == values[r]
            row = np.zeros(robot.nv)
            for body, p, sign in ((a, p1, -1.0), (b, p2, 1.0)):
                joint = int(task.joints[body])
                Jj = pin.getJointJacobian(robot.model, robot.data, joint, frame)
                arm = p - robot.data.oMi[joint].translation
                row += sign * (n @ Jj[:3] + np.cross(arm, n) @ Jj[3:])
            np.testing.assert_allclose(J[r], row, rtol=0, atol=1e-12)
