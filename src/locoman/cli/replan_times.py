"""``locoman run --replan-times``: the replans' compute times recorded in a run's JSON.

``FILE`` is a run's JSON (``locoman run --json``) or ``FILE:INDEX`` the line of a sweep's
``runs.jsonl`` whose ``index`` is INDEX; the times are its ``replans[1:].ms`` [ms] (the
initial plan's time delays nothing), which `ReplanSettings.compute_ms` replays.
"""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

from locoman.errors import InvalidInput


def read_replan_times(spec: str) -> tuple[float, ...]:
    """The recorded compute times [ms] of the replans after the initial plan in ``spec``
    (``FILE`` or ``FILE:INDEX``, see the module); InvalidInput names what is wrong."""
    match = re.fullmatch(r"(.+):(\d+)", spec)
    path, index = (Path(match[1]), int(match[2])) if match else (Path(spec), None)
    if not path.is_file():
        raise InvalidInput(f"--replan-times: no file {str(path)!r}")
    try:
        text = path.read_text()
        if index is None:
            record = json.loads(text)
        else:
            lines = (json.loads(line) for line in text.splitlines() if line.strip())
            record = next((r for r in lines if r.get("index") == index), None)
    except (UnicodeDecodeError, json.JSONDecodeError, AttributeError) as error:
        raise InvalidInput(f"--replan-times: {path} is not a run's JSON ({error})") from None
    if record is None:
        raise InvalidInput(f"--replan-times: {path} has no run with index {index}")
    return _times(record, spec)


def _times(record: Any, spec: str) -> tuple[float, ...]:
    replans = record.get("replans") if isinstance(record, dict) else None
    if not isinstance(replans, list) or not replans:
        raise InvalidInput(f"--replan-times: {spec} has no 'replans' list (a run's JSON has one)")
    try:
        return tuple(float(r["ms"]) for r in replans[1:])
    except (TypeError, KeyError, ValueError):
        raise InvalidInput(f"--replan-times: a replan of {spec} has no number 'ms'") from None
