"""The stack's rows reproduce their saved values (tests/control/reference_rows.py) to 1e-12:
making the control tick cheaper must not change a row."""

from __future__ import annotations

import numpy as np
import pytest

from tests.control.reference_rows import DATA, arrays


@pytest.fixture(scope="module")
def saved() -> dict[str, np.ndarray]:
    with np.load(DATA) as data:
        return {key: data[key] for key in data.files}


def test_every_saved_row_and_error_is_reproduced_to_1e_12(saved):
    current = arrays()
    assert sorted(current) == sorted(saved)
    for key, reference in saved.items():
        assert current[key].shape == reference.shape, key
        np.testing.assert_allclose(current[key], reference, rtol=0.0, atol=1e-12, err_msg=key)


def test_the_cases_exercise_partial_activations_and_moving_targets(saved):
    """The reference is not degenerate: rates differ from -gain * e (feedforward and blends)
    and the hand rows come in the three shapes (3, 6 and both hands' 6)."""
    sizes = {saved[f"{c}/hand_gaze/hand/error"].size for c in range(8)}
    assert sizes == {3, 6}
    assert np.abs(saved["0/feet_com/rate"]).max() > 1e-3
