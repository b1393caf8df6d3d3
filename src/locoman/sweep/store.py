"""A sweep's directory: ``sweep.json`` (what the sweep is), ``runs.jsonl`` (one line per
finished run, appended and flushed as each finishes) and the summaries.

The same sweep (scenario, options and seed) in the same directory resumes: the runs already
in ``runs.jsonl`` with the configuration drawn for their index are kept, the others run. A
line cut short (a sweep killed while writing it) is dropped.
"""

from __future__ import annotations

import json
import math
import os
from pathlib import Path
from typing import Any

from locoman.errors import InvalidInput

MANIFEST, RUNS = "sweep.json", "runs.jsonl"


class Store:
    """The directory ``out`` of the sweep described by ``manifest`` (a JSON object)."""

    def __init__(self, out: str | Path, manifest: dict[str, Any]):
        self.out = Path(out)
        self.manifest = manifest
        if self.out.exists() and not self.out.is_dir():
            raise InvalidInput(f"--out {self.out} is a file: give a directory")
        try:
            self.out.mkdir(parents=True, exist_ok=True)
        except OSError as e:
            raise InvalidInput(f"--out {self.out}: cannot create it ({e.strerror})") from e
        if not os.access(self.out, os.W_OK):
            raise InvalidInput(f"--out {self.out} is not writable")
        path = self.out / MANIFEST
        if path.exists():
            old = json.loads(path.read_text())
            if old != manifest:
                changed = sorted(k for k in {*old, *manifest} if old.get(k) != manifest.get(k))
                raise InvalidInput(
                    f"--out {self.out} holds another sweep (its {', '.join(changed)} differ): "
                    "give another directory, or the same options to resume it"
                )
        else:
            write_atomic(path, json.dumps(manifest, indent=2) + "\n")

    def finished(self) -> list[dict[str, Any]]:
        """The rows in ``runs.jsonl``, a cut-short last line dropped (and the file mended)."""
        path = self.out / RUNS
        if not path.exists():
            return []
        rows, good = [], []
        for line in path.read_text().splitlines():
            try:
                rows.append(json.loads(line))
                good.append(line)
            except json.JSONDecodeError:
                break
        write_atomic(path, "".join(f"{line}\n" for line in good))
        return rows

    def append(self, row: dict[str, Any]) -> None:
        """Add one run's row to ``runs.jsonl``, on disk before returning."""
        with open(self.out / RUNS, "a") as f:
            f.write(_line(row))
            f.flush()
            os.fsync(f.fileno())

    def rewrite(self, rows: list[dict[str, Any]]) -> None:
        """``runs.jsonl`` holding ``rows`` only."""
        text = "".join(_line(r) for r in rows)
        write_atomic(self.out / RUNS, text)


def write_atomic(path: Path, text: str | bytes) -> None:
    """Write ``path`` through a temporary file renamed over it (never half written)."""
    tmp = path.with_name(f".{path.name}.tmp")
    if isinstance(text, bytes):
        tmp.write_bytes(text)
    else:
        tmp.write_text(text)
    os.replace(tmp, path)


def _line(row: dict[str, Any]) -> str:
    """One JSON line of ``row``: numpy values as plain ones, NaN and inf as null."""
    return json.dumps(_plain(row), allow_nan=False) + "\n"


def _plain(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if hasattr(value, "tolist"):
        return _plain(value.tolist())
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value
