"""`locoman.hqp.linalg_core.apply_right` against the reflectors multiplied out one by one."""

import numpy as np
import pytest


def _reflectors(work: np.ndarray, v0: int, c0: int, k: int, tau: np.ndarray, count: int):
    """``H_0 ... H_{count-1}`` (k, k) of `row_space_qr`'s reflectors, formed explicitly."""
    Q = np.eye(k)
    for j in range(count):
        v = np.zeros(k)
        v[j] = 1.0
        v[j + 1 :] = work[v0 + j, c0 + j + 1 : c0 + k]
        Q = Q @ (np.eye(k) - tau[j] * np.outer(v, v))
    return Q


@pytest.mark.parametrize("seed", range(30))
def test_the_block_reflector_is_the_product_of_the_reflectors(seed):
    """Random shapes (one row to many, offsets, rank-deficient rows, fewer reflectors than
    columns): the block applied in place equals ``Z H_0 ... H_{r-1}`` to 1e-13, and the rest
    of Z is untouched."""
    from locoman.hqp.linalg_core import apply_right, row_space_qr

    rng = np.random.default_rng(seed)
    count, k, c0 = int(rng.integers(1, 9)), int(rng.integers(2, 40)), int(rng.integers(0, 4))
    work = rng.standard_normal((count + 2, c0 + k))
    if count > 2:
        work[1] = work[0] + work[2]  # rank deficient
    tau, perm = np.zeros(count + 2), np.zeros(count + 2, dtype=np.int64)
    rank = row_space_qr(work, 1, count, c0, k, tau, perm, 1e-12)
    rows, z0 = int(rng.integers(1, 35)), int(rng.integers(0, 3))
    Z = rng.standard_normal((z0 + rows + 1, c0 + k))
    expected = Z.copy()
    expected[z0 : z0 + rows, c0:] = Z[z0 : z0 + rows, c0:] @ _reflectors(work, 1, c0, k, tau, rank)
    apply_right(Z, z0, z0 + rows, work, 1, c0, k, tau, rank)
    np.testing.assert_allclose(Z, expected, rtol=0, atol=1e-13 * max(1.0, np.abs(Z).max()))
