"""A command's output options (``--json``, ``--plot``, ``--video``) checked before any work."""

from __future__ import annotations

import argparse
from collections.abc import Callable, Sequence
from pathlib import Path

from locoman.outputs import check_output

Formats = Sequence[str] | Callable[[], Sequence[str]]


def check_outputs(args: argparse.Namespace, **formats: Formats) -> dict[str, Path | None]:
    """Each option ``name`` of ``formats`` (``json=JSON_FORMATS``, ...) checked as an output
    file (`locoman.outputs.check_output`); None for an option not given. The paths are also
    the ``args.activity``'s outputs (named in the line of an interrupted command).

    Raises:
        InvalidInput: a path that cannot be written.
    """
    paths: dict[str, Path | None] = {}
    for name, allowed in formats.items():
        value = getattr(args, name)
        if value is None:
            paths[name] = None
            continue
        options = allowed() if callable(allowed) else allowed
        paths[name] = check_output(value, option=f"--{name}", formats=options)
    activity = getattr(args, "activity", None)
    if activity is not None:
        activity.outputs = [p for p in paths.values() if p is not None]
    return paths
