"""Bad input: each defect raises InvalidProblem (or UnknownChoice) with its exact message."""

import numpy as np
import pytest

from locoman.errors import InvalidProblem, UnknownChoice
from locoman.hqp import Level, solve


def _eq(A, b):
    return Level.equality(np.atleast_2d(np.asarray(A, float)), np.atleast_1d(b))


EYE = np.eye(2)


@pytest.mark.parametrize(
    ("call", "message", "level", "row"),
    [
        (
            lambda: solve([Level(np.ones((2, 3)), 0, 0), Level(np.ones((1, 4)), 0, 0)]),
            "level 1: A has 4 columns, expected n = 3",
            1,
            None,
        ),
        (
            lambda: solve([Level([[1.0, np.nan]], 0, 0)]),
            "level 0, row 0: A[0, 1] is nan (A must be finite)",
            0,
            0,
        ),
        (
            lambda: solve([_eq([1.0, 0.0], 0.0), Level([[1.0, np.inf]], 0, 0)]),
            "level 1, row 0: A[0, 1] is inf (A must be finite)",
            1,
            0,
        ),
        (
            lambda: solve([Level(EYE, [0, 2], [1, 1])]),
            "level 0, row 1: lower > upper (2 > 1)",
            0,
            1,
        ),
        (
            lambda: solve([Level(EYE, [0, np.inf], [1, np.inf])]),
            "level 0, row 1: lower is +inf (only -inf is allowed)",
            0,
            1,
        ),
        (
            lambda: solve([Level(EYE, [0, -np.inf], [1, -np.inf])]),
            "level 0, row 1: upper is -inf (only +inf is allowed)",
            0,
            1,
        ),
        (
            lambda: solve([Level(EYE, [0, 0, 0], [1, 1])]),
            "level 0: lower has shape (3,), expected (2,) for 2 rows of A",
            0,
            None,
        ),
        (
            lambda: solve([Level(EYE, 0, 0)], lb=[0, 1], ub=[1, 0]),
            "bounds contradict at index 1: lb > ub (1 > 0)",
            None,
            1,
        ),
        (
            lambda: solve([Level(EYE, 0, 0)], lb=[0, 1, 2]),
            "lb has shape (3,), expected (2,)",
            None,
            None,
        ),
        (
            lambda: solve([Level(EYE, 0, 0)], x0=[np.nan, 0]),
            "x0[0] is nan (x0 must be finite)",
            None,
            0,
        ),
    ],
)
def test_bad_input_names_the_level_and_row(call, message, level, row):
    with pytest.raises(InvalidProblem) as info:
        call()
    assert str(info.value) == message
    assert (info.value.level, info.value.row) == (level, row)


def test_unknown_backend_lists_the_valid_ones():
    with pytest.raises(UnknownChoice) as info:
        solve([Level(EYE, 0, 0)], backend="magic")
    assert str(info.value) == "unknown backend 'magic'; valid: auto, cascade, daqp"
