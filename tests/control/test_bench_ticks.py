"""The exact law's closed loops of `locoman bench control` tick by tick against the recorded
ones (`tests/control/bench_ticks.py`): a faster tick must give the same answers."""

import numpy as np
import pytest

from locoman.bench.control import MOTIONS
from tests.control.bench_ticks import CPU, DATA, EVERY, cpu_signature, walk

TOL = 1e-12  # [m/s, rad/s], per entry of v


@pytest.mark.parametrize("motion", MOTIONS)
def test_every_tick_of_the_bench_walks_is_the_recorded_one(robot, motion):
    recorded_on = CPU.read_text().strip()
    if cpu_signature() != recorded_on:
        pytest.skip(
            f"the ticks were recorded on {recorded_on!r}, this is {cpu_signature()!r}: numba "
            "rounds differently on another CPU; re-record with "
            "`python -m tests.control.bench_ticks` from the reference tree"
        )
    recorded = np.load(DATA)[motion]
    v, certified = walk(robot, motion)
    assert certified == len(v)
    v = v[::EVERY]
    assert v.shape == recorded.shape
    assert np.abs(v - recorded).max() <= TOL
