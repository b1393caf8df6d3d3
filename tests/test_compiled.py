"""`locoman.compiled`: numba on the first call only, the same results as the plain function."""

import subprocess
import sys

import numpy as np

from locoman.compiled import compiled


def _cumulative(x: np.ndarray) -> np.ndarray:
    out = np.empty_like(x)
    total = 0.0
    for i in range(x.shape[0]):
        total += x[i]
        out[i] = total
    return out


def test_a_compiled_loop_gives_what_python_gives():
    """The same floats, in the same order of operations, as the interpreted loop."""
    x = np.random.default_rng(0).standard_normal(1000)
    assert np.array_equal(compiled(_cumulative)(x), _cumulative(x))


def test_importing_the_planner_does_not_import_numba():
    """numba (0.5 to 0.9 s to import) waits for the first compiled call."""
    code = "import sys, locoman.planning, locoman.tasks; print('numba' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
