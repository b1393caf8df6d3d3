"""locoman.walking is pure numerics: it imports nothing of locoman but the foundation floor
(`errors`, `checks`, `geometry`, which import nothing else of locoman) and the package root
(which imports nothing)."""

from __future__ import annotations

import json
import subprocess
import sys


def _imported_by(module: str) -> list[str]:
    code = (
        f"import json, sys, {module}; "
        "print(json.dumps(sorted(m for m in sys.modules if m.startswith('locoman'))))"
    )
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return [m for m in json.loads(run.stdout) if not m.startswith(module)]


def test_walking_imports_only_the_foundation_floor_from_locoman():
    assert _imported_by("locoman.walking") == [
        "locoman",
        "locoman.checks",
        "locoman.errors",
        "locoman.geometry",
    ]


def test_the_foundation_floor_imports_nothing_else_of_locoman():
    assert _imported_by("locoman.geometry") == [
        "locoman",
        "locoman.checks",
        "locoman.errors",
    ]
