"""Test-session settings: one OpenMP thread per worker.

ProxQP (the reference of the HQP tests) is built with OpenMP; with two xdist workers on two
cores, spinning OpenMP threads starve each other (one reference solve took 630 s instead of
0.1 s). libgomp reads the variable when it is loaded, so it is set before any test imports it.
"""

import os

import pytest

os.environ.setdefault("OMP_NUM_THREADS", "1")


@pytest.fixture(scope="session")
def without_renderer():
    """``without_renderer(error)`` when no headless OpenGL backend starts: the test is skipped,
    but fails under CI (``CI`` set to true, 1 or yes), where a broken renderer must not pass
    unseen."""

    def handle(error: Exception) -> None:
        message = f"no headless OpenGL backend can start here: {error}"
        if os.environ.get("CI", "").strip().lower() in ("true", "1", "yes"):
            pytest.fail(f"{message} (CI is set: rendering must work)", pytrace=False)
        pytest.skip(message)

    return handle
