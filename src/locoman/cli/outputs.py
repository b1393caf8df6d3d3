"""A command's output options (``--json``, ``--plot``, ``--video``): checked before any work,
written as a set after it."""

from __future__ import annotations

import argparse
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

from locoman.cli.interrupt import Activity
from locoman.outputs import OutputSet, check_output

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


def write_results(
    outputs: OutputSet,
    paths: Mapping[str, Path | None],
    activity: Activity,
    *,
    payload: Mapping[str, Any],
    draw: Callable[[Path], object],
) -> None:
    """Write ``payload`` to ``--json`` and ``draw(path)`` to ``--plot`` (those given) into
    ``outputs``, then commit the set (noted in ``activity``)."""
    activity.doing = "writing the outputs"
    json_path, plot_path = paths.get("json"), paths.get("plot")
    if json_path is not None:
        outputs.write_json(json_path, payload)
    if plot_path is not None:
        draw(outputs.path(plot_path))
    activity.written = outputs.commit()
