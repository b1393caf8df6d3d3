"""The virtual footstep chain: poses, analytic Jacobians, step in place, sides."""

import numpy as np
import pytest

from locoman.geometry import relative
from locoman.planning.chain import FootstepChain


@pytest.fixture
def chain():
    return FootstepChain(
        support=np.array([0.2, 0.1, 0.3]), other=np.array([0.1, -0.1, 0.2]), support_side="left"
    )


def test_sides_alternate_from_the_support_foot(chain):
    assert chain.sides(0) == ("right", "left")
    assert chain.sides(3) == ("right", "left", "right", "left", "right")


def test_footsteps_follow_the_links(chain):
    links = np.array([0.3, -0.2, 0.1, 0.25, 0.2, -0.05])
    poses = chain.footsteps(links)
    assert poses.shape == (4, 3)
    np.testing.assert_allclose(poses[:2], [chain.other, chain.support])
    np.testing.assert_allclose(relative(poses[1], poses[2]), links[:3], atol=1e-12)
    np.testing.assert_allclose(relative(poses[2], poses[3]), links[3:], atol=1e-12)


@pytest.mark.parametrize("k", [0, 1, 2, 5])
def test_jacobians_match_finite_differences(chain, k):
    rng = np.random.default_rng(k)
    links = rng.normal(scale=0.3, size=3 * k)
    J = chain.jacobians(chain.footsteps(links))
    assert J.shape == (k + 2, 3, 3 * k)
    eps = 1e-6
    for i in range(3 * k):
        d = np.zeros(3 * k)
        d[i] = eps
        fd = (chain.footsteps(links + d) - chain.footsteps(links - d)) / (2 * eps)
        np.testing.assert_allclose(J[:, :, i], fd, atol=1e-8)


@pytest.mark.parametrize("k", [1, 2, 5, 9])
def test_jacobians_end_in_the_end_jacobian(chain, k):
    """Two compiled loops: every row's Jacobian, and the last row's alone (frozen replans)."""
    links = np.random.default_rng(10 + k).normal(scale=0.3, size=3 * k)
    footsteps = chain.footsteps(links)
    J = chain.jacobians(footsteps)
    np.testing.assert_array_equal(J[-1], chain.end_jacobian(footsteps))
    assert not J[:2].any()  # the current feet do not move
    for i in range(k):  # link i + 1 moves footprints i + 1 .. k only
        assert not J[: i + 2, :, 3 * i : 3 * i + 3].any()


def test_step_in_place_moves_nothing(chain):
    links = np.array([0.3, -0.2, 0.1])
    longer = chain.step_in_place(links)
    poses = chain.footsteps(longer)
    np.testing.assert_allclose(poses[-1], poses[-3], atol=1e-12)
    np.testing.assert_allclose(
        chain.footsteps(chain.step_in_place(np.zeros(0)))[-1], chain.other, atol=1e-12
    )


def test_links_from_footsteps_roundtrip(chain):
    links = np.array([0.3, -0.2, 0.1, 0.25, 0.2, -0.05])
    np.testing.assert_allclose(
        chain.links_from_footsteps(chain.footsteps(links)[2:]), links, atol=1e-12
    )


def test_links_from_no_footsteps_are_empty(chain):
    assert chain.links_from_footsteps(np.zeros((0, 3))).shape == (0,)
