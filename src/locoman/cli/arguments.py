"""What every command's arguments share: the parser (one-line errors, exit 2), the help
formatter (every default shown), the argument types, the 200-character error line."""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Callable
from typing import Any, NoReturn

EXIT_OK, EXIT_FAILED, EXIT_BAD_INPUT, EXIT_INTERRUPTED = 0, 1, 2, 130
MAX_LINE = 200
"""An error line on stderr is at most this many characters (longer ones are elided)."""
SHOWN_ARGUMENTS = 5
"""Unrecognized arguments listed in an error before the rest is counted."""


def one_line(text: str, limit: int = MAX_LINE) -> str:
    """``text`` on one line of at most ``limit`` characters (the end elided)."""
    line = " ".join(text.split())
    return line if len(line) <= limit else line[: limit - 4] + " ..."


def report(summary: str, *, command: str, failure: str | None) -> int:
    """Print the ``summary`` line on stdout and, for a job that failed, its reason ``failure``
    on stderr; returns the exit code (`EXIT_OK` or `EXIT_FAILED`)."""
    print(summary)
    if failure is None:
        return EXIT_OK
    print(one_line(f"locoman {command}: {failure}"), file=sys.stderr)
    return EXIT_FAILED


class HelpFormatter(argparse.HelpFormatter):
    """argparse's formatter with the default of every option that has one appended."""

    def _get_help_string(self, action: argparse.Action) -> str | None:
        text = action.help or ""
        default = action.default
        shown = not (default is None or default is False or default is argparse.SUPPRESS)
        shown = shown and default != []
        if shown and "%(default)" not in text and action.option_strings:
            if isinstance(default, list | tuple):
                default = " ".join(str(v) for v in default)
            text += f" (default: {str(default).replace('%', '%%')})"
        return text


class Parser(argparse.ArgumentParser):
    """argparse with one error line (at most `MAX_LINE` characters) on stderr and exit 2.

    Args:
        populate: adds the parser's arguments when it is first used (to parse or to print its
            help), so that building the parsers of every command imports nothing heavy.
    """

    def __init__(
        self,
        *args: Any,
        populate: Callable[[argparse.ArgumentParser], None] | None = None,
        **kwargs: Any,
    ):
        kwargs.setdefault("formatter_class", HelpFormatter)
        super().__init__(*args, **kwargs)
        self._populate = populate

    def _ready(self) -> None:
        if self._populate is not None:
            populate, self._populate = self._populate, None
            populate(self)

    def parse_known_args(self, args: Any = None, namespace: Any = None) -> Any:
        self._ready()
        return super().parse_known_args(args, namespace)

    def format_usage(self) -> str:
        self._ready()
        return super().format_usage()

    def format_help(self) -> str:
        self._ready()
        return super().format_help()

    def error(self, message: str) -> NoReturn:
        self.exit(EXIT_BAD_INPUT, one_line(f"{self.prog}: error: {message}") + "\n")

    def parse_args(self, args: Any = None, namespace: Any = None) -> Any:
        parsed, extras = self.parse_known_args(args, namespace)
        if extras:
            shown = " ".join(extras[:SHOWN_ARGUMENTS])
            more = f" ... ({len(extras)} in all)" if len(extras) > SHOWN_ARGUMENTS else ""
            self.error(f"unrecognized arguments: {shown}{more}")
        return parsed


def finite(text: str) -> float:
    """A finite float."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"{text!r} is not a finite number")
    return value


def count(text: str) -> int:
    """An integer >= 0 (a seed)."""
    value = _integer(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"{text!r} is negative: a seed is an integer >= 0")
    return value


def bounded(lo: int, hi: int) -> Callable[[str], int]:
    """The type of an integer in [lo, hi]."""

    def parse(text: str) -> int:
        value = _integer(text)
        if not lo <= value <= hi:
            raise argparse.ArgumentTypeError(f"{value} is not in [{lo}, {hi}]")
        return value

    parse.__name__ = f"integer in [{lo}, {hi}]"
    return parse


def _integer(text: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None


def add_quiet(parser: argparse.ArgumentParser) -> None:
    """``--quiet``: no progress bar."""
    parser.add_argument(
        "--quiet", action="store_true", help="no progress bar (shown on stderr when a terminal)"
    )
