"""The BLAS thread limit: applied where locoman's loops start, never when locoman is imported."""

import json
import os
import subprocess
import sys

import pytest

from locoman.errors import InvalidInput
from locoman.threads import ENV, limit_blas_threads

PROBE = """
import json, os
from threadpoolctl import threadpool_info
def blas():
    return sorted({lib["num_threads"] for lib in threadpool_info() if lib["user_api"] == "blas"})
import numpy, scipy.linalg, cv2, mujoco, pinocchio  # OpenCV sets LD_LIBRARY_PATH itself
before, threads_before = dict(os.environ), blas()
import locoman, locoman.planning, locoman.control, locoman.scenarios
after_import = {"env_unchanged": dict(os.environ) == before, "threads": blas()}
from locoman.control import WholeBodyController
from locoman.robots import Robot
WholeBodyController(Robot())
print(json.dumps({"before": threads_before, "import": after_import, "use": blas()}))
"""


def test_import_changes_nothing_and_the_first_controller_limits_blas_to_one_thread():
    env = {k: v for k, v in os.environ.items() if k not in ("OMP_NUM_THREADS", ENV)}
    env["OPENBLAS_NUM_THREADS"] = "2"
    run = subprocess.run(
        [sys.executable, "-c", PROBE], capture_output=True, text=True, check=True, env=env
    )
    seen = json.loads(run.stdout)
    assert seen["before"] == [2]
    assert seen["import"] == {"env_unchanged": True, "threads": [2]}
    assert seen["use"] == [1]


def test_zero_leaves_the_threads_alone(monkeypatch):
    monkeypatch.setenv(ENV, "0")
    assert limit_blas_threads() == 0


@pytest.mark.parametrize("value", ["-1", "two", "1.5"])
def test_a_bad_limit_names_the_variable(monkeypatch, value):
    monkeypatch.setenv(ENV, value)
    with pytest.raises(InvalidInput, match=f"{ENV} must be a whole number >= 0"):
        limit_blas_threads()
