"""Built-in robot profiles and the ``--robot NAME|FILE.toml`` option of the command line.

Built in: ``jvrc1`` (the default), ``talos`` and ``g1`` (the last two need the extra
``locoman[robots]``, which installs example-robot-data). Anything else is a profile file.
"""

from __future__ import annotations

import argparse
from functools import cache
from pathlib import Path

from locoman.errors import InvalidInput
from locoman.robots.description import RobotDescription
from locoman.robots.profile import read_profile

DATA = Path(__file__).parent / "data"
BUILTIN = ("jvrc1", "talos", "g1")
DEFAULT = "jvrc1"


def builtin_profile(name: str) -> Path:
    """The profile file of a built-in robot."""
    return DATA / f"{name}.toml"


def load_description(robot: str | Path = DEFAULT) -> RobotDescription:
    """The description of a built-in robot (by name) or of a profile file (a path ending in
    ``.toml``); InvalidInput naming the allowed values when it is neither."""
    text = str(robot)
    if text in BUILTIN:
        return _builtin(text)
    if text.endswith(".toml"):
        if not Path(text).is_file():
            raise InvalidInput(f"robot profile {text} does not exist")
        return read_profile(text)
    raise InvalidInput(
        f"unknown robot {text!r}; valid: {', '.join(BUILTIN)}, or a profile FILE.toml"
    )


@cache
def _builtin(name: str) -> RobotDescription:
    return read_profile(builtin_profile(name))


def add_robot_argument(parser: argparse.ArgumentParser) -> None:
    """Add ``--robot NAME|FILE.toml`` (default ``jvrc1``) to a command's parser; pass the
    value to `locoman.robots.load_robot`."""
    parser.add_argument(
        "--robot",
        default=DEFAULT,
        metavar="NAME|FILE.toml",
        help=f"robot: {', '.join(BUILTIN)} (default {DEFAULT}), or a profile file",
    )
