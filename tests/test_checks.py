"""The input checks of `locoman.checks`: each accepts what is allowed and names what is not."""

import math

import numpy as np
import pytest

from locoman.checks import (
    check_range,
    finite,
    nonnegative,
    positive,
    positive_attributes,
    ticks,
    validate_point,
    validate_vector,
)
from locoman.errors import InvalidInput


class Box:
    pass


def test_numbers_pass_through_as_floats_and_bad_ones_are_named():
    assert finite("x", 2, "[m]") == 2.0 and isinstance(finite("x", 2, "[m]"), float)
    assert positive("dt", 0.005, "[s]") == 0.005 and nonnegative("lift", 0.0, "[m]") == 0.0
    with pytest.raises(InvalidInput, match=r"^x must be a finite number \[m\], got True$"):
        finite("x", True, "[m]")
    with pytest.raises(InvalidInput, match=r"^dt must be positive \[s\], got 0.0$"):
        positive("dt", 0.0, "[s]")
    with pytest.raises(InvalidInput, match=r"^lift must be >= 0 \[m\], got -1.0$"):
        nonnegative("lift", -1.0, "[m]")
    assert ticks("step", 0.8, 0.005) == 160
    with pytest.raises(InvalidInput, match=r"must be a multiple of dt"):
        ticks("step", 0.8012, 0.005)


def test_attributes_ranges_points_and_vectors():
    positive_attributes(Box(), side=0.1)
    with pytest.raises(InvalidInput, match=r"^Box.side must be > 0, got nan$"):
        positive_attributes(Box(), side=math.nan)
    check_range("x", 1.5, (1.0, 2.0))
    with pytest.raises(InvalidInput, match=r"^x must be in \[1.0, 2.0\] m, got 2.5$"):
        check_range("x", 2.5, (1.0, 2.0))
    np.testing.assert_array_equal(validate_point([1, 2, 3], "p"), [1.0, 2.0, 3.0])
    with pytest.raises(InvalidInput, match=r"^p must be 3 finite numbers \[m\], got shape \(2,\)$"):
        validate_point([1, 2], "p")
    v = np.zeros(2)
    assert validate_vector(v, 2, "v") is not v
    with pytest.raises(InvalidInput, match=r"^v must be 2 finite numbers"):
        validate_vector([0.0, np.inf], 2, "v")
