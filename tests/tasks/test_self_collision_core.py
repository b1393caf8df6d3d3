"""The compiled self-collision loops against their numpy references: the capsule distances of
the broad phase (`capsules.segment_distances`, degenerate segments included) and the witness
rows (the batched matmul they replaced), with the augmented columns zero."""

import numpy as np

from locoman.tasks.capsules import segment_distances
from locoman.tasks.self_collision_core import near_pairs, witness_jacobian


def _segments(rng, count):
    """(count, 3, 2) segments: general, parallel, crossing, and points (zero length)."""
    a = rng.normal(size=(count, 3))
    b = a + rng.normal(size=(count, 3)) * rng.choice([0.0, 1e-7, 0.3, 1.0], size=(count, 1))
    return np.stack([a, b], axis=-1)


def test_capsule_distances_are_the_numpy_ones():
    rng = np.random.default_rng(4)
    count = 400
    seg = _segments(rng, 2 * count)
    seg[1::4, :, :] = seg[0::4, :, :] + np.array([0.0, 0.2, 0.0])[:, None]  # parallel pairs
    H = np.tile(np.hstack([np.eye(3), np.zeros((3, 1))]), (2 * count, 1, 1))
    ends = np.concatenate([seg, np.ones((2 * count, 1, 2))], axis=1)
    centre = np.hstack([seg.mean(axis=2), np.ones((2 * count, 1))])
    radius = rng.uniform(0.0, 0.1, 2 * count)
    pairs = np.arange(2 * count).reshape(count, 2)
    i, j = pairs[:, 0], pairs[:, 1]
    gap = segment_distances(seg[i, :, 0], seg[i, :, 1], seg[j, :, 0], seg[j, :, 1])
    gap -= radius[i] + radius[j]
    reach = np.full(count, np.inf)
    for r in range(count):
        one = pairs[r : r + 1]
        args = (H, centre, ends, radius, one, reach[r : r + 1])
        assert near_pairs(*args, gap[r] + 1e-12, 0.0).tolist() == [0]
        assert near_pairs(*args, gap[r] - 1e-12, 0.0).tolist() == []


def test_sphere_filter_drops_far_pairs_in_order():
    rng = np.random.default_rng(5)
    seg = _segments(rng, 40)
    H = np.tile(np.hstack([np.eye(3), np.zeros((3, 1))]), (40, 1, 1))
    ends = np.concatenate([seg, np.ones((40, 1, 2))], axis=1)
    centre = np.hstack([seg.mean(axis=2), np.ones((40, 1))])
    pairs = np.array([(a, b) for a in range(40) for b in range(a + 1, 40)])
    apart = np.linalg.norm(centre[pairs[:, 0], :3] - centre[pairs[:, 1], :3], axis=1)
    reach = np.full(len(pairs), np.median(apart))
    kept = near_pairs(H, centre, ends, np.zeros(40), pairs, reach, np.inf, 0.0)
    np.testing.assert_array_equal(kept, np.flatnonzero(apart < reach))


def test_witness_rows_are_the_batched_matmul():
    rng = np.random.default_rng(6)
    m, bodies, nv, n = 25, 12, 20, 29
    points, normals = rng.normal(size=(m, 2, 3)), rng.normal(size=(m, 3))
    pairs = rng.integers(0, bodies, size=(m, 2))
    masks = (rng.uniform(size=(bodies, nv)) < 0.5).astype(float)
    J_world = rng.normal(size=(6, nv))
    want = np.zeros((m, nv))
    for side, sign in ((0, -1.0), (1, 1.0)):
        weights = np.concatenate([normals, np.cross(points[:, side], normals)], axis=1)
        want += sign * (weights @ J_world) * masks[pairs[:, side]]
    J = witness_jacobian(points, normals, pairs, masks, J_world, n)
    np.testing.assert_allclose(J[:, :nv], want, rtol=0, atol=1e-13)
    assert not J[:, nv:].any()
