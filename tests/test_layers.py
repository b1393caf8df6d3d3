"""The import-linter contracts of pyproject.toml catch an upward import (`make lint` runs them)."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
LINT_IMPORTS = Path(sys.executable).with_name("lint-imports")
VIOLATION = "locoman.hqp is not allowed to import locoman.planning"


def _lint(src: Path) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "PYTHONPATH": str(src)}
    return subprocess.run(
        [str(LINT_IMPORTS), str(ROOT / "pyproject.toml"), "--no-cache"],
        capture_output=True,
        text=True,
        env=env,
        cwd=src,
        check=False,
    )


@pytest.mark.skipif(not LINT_IMPORTS.exists(), reason="import-linter is not installed")
def test_an_upward_import_breaks_the_layers_contract(tmp_path):
    src = tmp_path / "src"
    shutil.copytree(ROOT / "src" / "locoman", src / "locoman")
    assert VIOLATION not in _lint(src).stdout
    (src / "locoman" / "hqp" / "upward.py").write_text("import locoman.planning\n")
    run = _lint(src)
    assert run.returncode != 0
    assert VIOLATION in run.stdout
