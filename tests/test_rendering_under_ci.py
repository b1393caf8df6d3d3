"""A rendering test skips where no headless OpenGL backend starts, but fails under CI."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

RENDER_TEST = (
    "tests/sim/test_render.py::test_stereo_images_see_the_ball_where_the_camera_model_projects_it"
)
# PyOpenGL imported for GLX first: locoman's renderer refuses to start, as without EGL/OSMesa
BROKEN = "import OpenGL, sys, pytest; sys.exit(pytest.main(sys.argv[1:]))"


@pytest.mark.parametrize(("ci", "outcome"), [("true", "1 error"), ("", "1 skipped")])
def test_no_renderer_skips_but_fails_under_ci(ci, outcome):
    root = Path(__file__).parent.parent
    env = dict(os.environ, CI=ci, MUJOCO_GL="glx", PYOPENGL_PLATFORM="glx")
    run = subprocess.run(
        [sys.executable, "-c", BROKEN, "-q", "-n", "0", "-p", "no:cacheprovider", RENDER_TEST],
        cwd=root,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert outcome in run.stdout, run.stdout + run.stderr
    assert "no headless OpenGL backend can start here" in run.stdout
    assert (run.returncode != 0) == (ci == "true")
