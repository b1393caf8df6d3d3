"""The ``locoman`` command: ``plan``, ``run``, ``bench`` (and the commands of other packages).

The contract (docs/cli.md): exit 0 on success, 1 when the job ran but failed (unreachable
target, robot fell), 2 on bad input, 130 when interrupted (Ctrl-C), always with a one-line
reason on stderr of at most 200 characters. Outputs are checked before any work and written
atomically, as a set.

A command is a module with ``add_parser(subparsers)`` (registering its parser, with
``set_defaults(handler=run)``) and ``run(args) -> int``, listed in `COMMANDS` with its summary;
the module is imported only when its command is used, so that ``locoman --help`` stays fast.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
from collections.abc import Sequence
from functools import partial
from typing import Any

from locoman.cli.arguments import (
    EXIT_BAD_INPUT,
    EXIT_FAILED,
    EXIT_INTERRUPTED,
    EXIT_OK,
    Parser,
    one_line,
)
from locoman.cli.interrupt import Activity, sigint_once
from locoman.errors import InvalidInput, LocomanError

COMMANDS = {
    "plan": ("locoman.cli.plan", "plan footsteps and the final posture for a hand target"),
    "run": ("locoman.cli.run", "run a scenario end to end (plan, walk, control, simulate)"),
    "bench": ("locoman.cli.bench", "run a benchmark and print its table"),
    "sweep": ("locoman.cli.sweep", "run a scenario many times over its envelope, on Ray"),
    "robot": ("locoman.robots.command", "draft a robot profile from a URDF, or check one"),
    "view": (
        "locoman.viewer.command",
        "open the browser viewer: drag the target, watch the plan follow, walk it",
    ),
}
"""Command name -> (its module, its line in ``locoman --help``), in the order listed. The
module is imported only when the command is used (its package may be slow to import)."""
MUJOCO_GL_VALUES = "egl or osmesa (headless), glx or glfw (with a display), disable"


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``locoman`` command."""
    parser = Parser(
        prog="locoman",
        description="Humanoid locomotion and manipulation as one prioritized optimization, "
        "with realtime footstep replanning (any humanoid from its profile, MuJoCo). Exit "
        "codes: 0 done, 1 the job "
        "failed, 2 bad input, 130 interrupted.",
    )
    sub = parser.add_subparsers(dest="command", metavar="command", parser_class=Parser)
    for name, (module, summary) in COMMANDS.items():
        sub.add_parser(name, help=summary, populate=partial(_command, name, module))
    return parser


def _command(name: str, module: str, parser: argparse.ArgumentParser) -> None:
    """Fill ``parser`` with the command ``name`` of ``module`` (its ``add_parser``)."""
    importlib.import_module(module).add_parser(_Into(name, parser))


class _Into:
    """What a command's ``add_parser(subparsers)`` sees: ``add_parser(name, **options)`` fills
    the parser already listed (its description; ``populate``, run at once) and returns it."""

    def __init__(self, name: str, parser: argparse.ArgumentParser):
        self.name = name
        self.parser = parser

    def add_parser(self, name: str, **options: Any) -> argparse.ArgumentParser:
        if name != self.name:
            raise ValueError(f"command module registers {name!r}, listed as {self.name!r}")
        self.parser.description = options.get("description", self.parser.description)
        populate = options.get("populate")
        if populate is not None:
            populate(self.parser)
        return self.parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit code."""
    with sigint_once():
        activity = Activity(command="")
        try:
            return _main(argv, activity)
        except KeyboardInterrupt:
            print(one_line(activity.interrupted()), file=sys.stderr)
            return EXIT_INTERRUPTED


def _main(argv: Sequence[str] | None, activity: Activity) -> int:
    parser = build_parser()
    words = sys.argv[1:] if argv is None else list(argv)
    activity.command = next((w for w in words if w in _names(parser)), "")
    try:
        args = parser.parse_args(words)
        if args.command is None:
            parser.print_help(sys.stderr)
            return EXIT_BAD_INPUT
        args.activity = activity
        code: int = args.handler(args)
    except InvalidInput as e:
        _say(activity, str(e))
        return EXIT_BAD_INPUT
    except LocomanError as e:
        _say(activity, str(e))
        return EXIT_FAILED
    except RuntimeError as e:
        if "MUJOCO_GL" not in str(e):
            raise
        value = os.environ.get("MUJOCO_GL", "")
        _say(activity, f"MUJOCO_GL={value!r} is not a rendering backend; use {MUJOCO_GL_VALUES}")
        return EXIT_BAD_INPUT
    return code


def _names(parser: argparse.ArgumentParser) -> list[str]:
    """The command names of ``parser``."""
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            return list(action.choices)
    return []


def _say(activity: Activity, message: str) -> None:
    """The one error line on stderr."""
    prefix = f"locoman {activity.command}" if activity.command else "locoman"
    print(one_line(f"{prefix}: {message}"), file=sys.stderr)


__all__ = ["EXIT_BAD_INPUT", "EXIT_FAILED", "EXIT_INTERRUPTED", "EXIT_OK", "build_parser", "main"]
