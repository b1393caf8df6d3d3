"""The compiled sole rows against the numpy assembly they replaced (robot rows: the frame's
linear Jacobian and the log's Jacobian times its angular one; chain rows: the footprint's
``-(x, y)`` and its yaw turning the target)."""

import numpy as np
import pytest

from locoman.tasks.sole import _sole_rows


@pytest.mark.parametrize("cols", [0, 3, 12])
def test_sole_rows_are_the_numpy_assembly(cols):
    rng = np.random.default_rng(cols)
    nv = 11
    offset, e_rot = rng.normal(size=3), rng.normal(size=3)
    J_frame, J_target = rng.normal(size=(3, 3)), rng.normal(size=(3, 3))
    J6 = np.asfortranarray(rng.normal(size=(6, nv)))  # Pinocchio's layout
    J_foot = rng.normal(size=(3, cols))
    error, J = _sole_rows(offset, e_rot, J_frame, J_target, J6, J_foot)
    J_chain = np.zeros((6, cols))
    J_chain[:2] = -J_foot[:2]
    J_chain[3:] = np.outer(J_target[:, 2], J_foot[2])
    want = np.hstack([np.vstack([J6[:3], J_frame @ J6[3:]]), J_chain])
    np.testing.assert_array_equal(error, np.concatenate([offset, e_rot]))
    np.testing.assert_allclose(J, want, rtol=0, atol=1e-14)
