"""The pattern generator reproduces its saved output (tests/walking/reference_walks.py) to 1e-9:
speed-ups of the generator must not change a trajectory."""

from __future__ import annotations

import numpy as np
import pytest

from tests.walking.reference_walks import DATA, arrays


@pytest.fixture(scope="module")
def saved() -> dict[str, np.ndarray]:
    with np.load(DATA) as data:
        return {key: data[key] for key in data.files}


@pytest.fixture(scope="module")
def current() -> dict[str, np.ndarray]:
    return arrays()


def test_every_saved_walk_is_reproduced_to_1e_9(saved, current):
    assert sorted(current) == sorted(saved)
    for key, reference in saved.items():
        value = current[key]
        assert value.shape == reference.shape, key
        if reference.dtype.kind in "iu":
            assert np.array_equal(value, reference), key
        else:
            np.testing.assert_allclose(value, reference, rtol=0.0, atol=1e-9, err_msg=key)
