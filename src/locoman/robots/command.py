"""The ``locoman robot`` command: ``init URDF`` drafts a profile, ``check FILE`` reviews one.

A command module of `locoman.cli` (``add_parser``, and a handler per subcommand); errors are
`InvalidInput` (exit 2) for bad arguments and files, `RobotDescriptionError` (exit 1) for a
URDF that cannot be drafted or a profile with problems.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from locoman.errors import InvalidInput, RobotDescriptionError

PROFILE_COMMENTS = {
    "urdf": "Drafted by `locoman robot init`; check the lines listed under 'check' in its output.",
}


def add_parser(sub: Any) -> None:
    """Register ``robot init`` and ``robot check`` on the subparsers ``sub``."""
    p = sub.add_parser(
        "robot",
        help="draft a robot profile from a URDF, or check one",
        description="Draft a robot profile (TOML, docs/robots.md) from a URDF alone, or load a "
        "profile, report its problems and draw the robot at half-sitting.",
    )
    what = p.add_subparsers(dest="robot_command", required=True, parser_class=type(p))
    init = what.add_parser("init", help="draft a profile from a URDF")
    init.add_argument("urdf", metavar="URDF", help="the robot's URDF file")
    init.add_argument("--out", metavar="FILE", help="write the profile here (default: stdout)")
    init.add_argument("--name", help="the robot's short name (default: the URDF's file name)")
    init.set_defaults(handler=_cmd_init)
    check = what.add_parser("check", help="load a profile, report problems, draw the robot")
    check.add_argument("profile", metavar="NAME|FILE.toml", help="a built-in name or a profile")
    check.add_argument("--png", metavar="FILE", help="drawing of the robot (default FILE.png)")
    check.set_defaults(handler=_cmd_check)


def _cmd_init(args: argparse.Namespace) -> int:
    from locoman.robots.draft import draft_profile
    from locoman.robots.profile import profile_to_toml, read_profile

    urdf = Path(args.urdf)
    if not urdf.is_file():
        raise InvalidInput(f"URDF {urdf} does not exist")
    if args.out is not None and not args.out.endswith(".toml"):
        raise InvalidInput(f"--out {args.out}: a profile file ends in .toml")
    draft = draft_profile(urdf, name=args.name)
    text = profile_to_toml(draft.description, comments=PROFILE_COMMENTS)
    log = sys.stderr if args.out is None else sys.stdout
    print(f"robot {draft.description.name}: {urdf}", file=log)
    print("found:", file=log)
    for line in draft.found:
        print(f"  {line}", file=log)
    print("check:", file=log)
    for line in draft.check:
        print(f"  {line}", file=log)
    if args.out is None:
        print(text)
        return 0
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(text)
    read_profile(out)  # what was written reads back
    print(f"wrote {out}", file=log)
    return 0


def _cmd_check(args: argparse.Namespace) -> int:
    from locoman.robots.check import draw, problems
    from locoman.robots.registry import load_robot

    robot = load_robot(args.profile)
    found = problems(robot)
    d = robot.description
    print(
        f"robot {d.name}: {robot.nv - 6} joints ({len(d.locked_joints)} locked), "
        f"{robot.mass:.1f} kg, CoM {robot.com(robot.half_sitting())[2]:.3f} m high at "
        f"half-sitting, sole {d.sole.length:.3f} x {d.sole.width:.3f} m"
    )
    for line in found:
        print(f"problem: {line}")
    stem = Path(args.profile).with_suffix("").name
    png = draw(robot, args.png or f"{stem}.png")
    print(f"drawing: {png}")
    if found:
        raise RobotDescriptionError(f"{len(found)} problem(s) in {args.profile}")
    return 0
