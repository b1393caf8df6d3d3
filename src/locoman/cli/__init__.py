"""The ``locoman`` command: ``plan``, ``run``, ``bench`` (and the commands of other packages).

The contract (docs/cli.md): exit 0 on success, 1 when the job ran but failed (unreachable
target, robot fell), 2 on bad input, 130 when interrupted (Ctrl-C), always with a one-line
reason on stderr of at most 200 characters. Outputs are checked before any work and written
atomically, as a set.

A command is a module with ``add_parser(subparsers)`` (registering its parser, with
``set_defaults(handler=run)``) and ``run(args) -> int``; its module imports only what argparse
needs, the rest inside ``run``, so that ``locoman --help`` stays fast. List it in `COMMANDS`.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
from collections.abc import Sequence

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

COMMANDS = (
    "locoman.cli.plan",
    "locoman.cli.run",
    "locoman.cli.bench",
    "locoman.cli.sweep",
    "locoman.robots.command",
    "locoman.viewer.command",
)
"""The modules of the commands, in the order ``locoman --help`` lists them."""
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
    for name in COMMANDS:
        importlib.import_module(name).add_parser(sub)
    return parser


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
