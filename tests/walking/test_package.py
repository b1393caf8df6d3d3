"""locoman.walking is pure numerics: it imports nothing of locoman but locoman.errors (and the
package root, which sets the BLAS thread limit)."""

from __future__ import annotations

import json
import subprocess
import sys


def test_walking_imports_only_errors_from_locoman():
    code = (
        "import json, sys, locoman.walking; "
        "print(json.dumps(sorted(m for m in sys.modules if m.startswith('locoman'))))"
    )
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    others = [m for m in json.loads(run.stdout) if not m.startswith("locoman.walking")]
    assert others == ["locoman", "locoman.errors", "locoman.threads"]
