"""The ``locoman robot`` command: ``init URDF`` drafts a profile, ``check FILE`` reviews one.

A command module of `locoman.cli` (``add_parser``, and a handler per subcommand); errors are
`InvalidInput` (exit 2) for bad arguments and files, `RobotDescriptionError` (exit 1) for a
URDF that cannot be drafted or a profile with problems.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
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
    check.add_argument("--png", metavar="FILE", help="drawing of the robot (default NAME.png)")
    check.set_defaults(handler=_cmd_check)


def _checked(args: argparse.Namespace, option: str, formats: Sequence[str]) -> Path | None:
    """The output file of ``--option`` checked before any work (None when not given), and
    named to the command's activity (`locoman.cli`'s interrupted line)."""
    from locoman.outputs import check_output

    value = getattr(args, option)
    if value is None:
        return None
    path = check_output(value, option=f"--{option}", formats=formats)
    activity = getattr(args, "activity", None)
    if activity is not None:
        activity.outputs = [path]
    return path


def _cmd_init(args: argparse.Namespace) -> int:
    from locoman.outputs import OutputSet
    from locoman.robots.draft import draft_profile
    from locoman.robots.profile import profile_to_toml, read_profile

    urdf = Path(args.urdf)
    if not urdf.is_file():
        raise InvalidInput(f"URDF {urdf} does not exist; give the robot's .urdf file")
    paths = {"out": _checked(args, "out", (".toml",))}
    draft = draft_profile(urdf, name=args.name)
    text = profile_to_toml(draft.description, comments=PROFILE_COMMENTS)
    log = sys.stderr if paths["out"] is None else sys.stdout
    print(f"robot {draft.description.name}: {urdf}", file=log)
    for title, lines in (("found", draft.found), ("check", draft.check)):
        print(f"{title}:", file=log)
        for line in lines:
            print(f"  {line}", file=log)
    out = paths["out"]
    if out is None:
        print(text)
        return 0
    with OutputSet([out]) as outputs:
        staged = outputs.path(out)
        staged.write_text(text)
        read_profile(staged)  # what is written reads back
        outputs.commit()
    print(f"wrote {out}", file=log)
    return 0


def _cmd_check(args: argparse.Namespace) -> int:
    from locoman.outputs import OutputSet, plot_formats
    from locoman.robots.check import draw, problems
    from locoman.robots.robot import load_robot
    from locoman.robots.stances import stance_problems

    if args.png is None:
        args.png = f"{Path(args.profile).with_suffix('').name}.png"
    paths = {"png": _checked(args, "png", plot_formats())}
    robot = load_robot(args.profile)
    found = problems(robot) + stance_problems(robot)
    d = robot.description
    print(
        f"robot {d.name}: {robot.nv - 6} joints ({len(d.locked_joints)} locked), "
        f"{robot.mass:.1f} kg, CoM {robot.com(robot.half_sitting())[2]:.3f} m high at "
        f"half-sitting, sole {d.sole.length:.3f} x {d.sole.width:.3f} m"
    )
    for line in found:
        print(f"problem: {line}")
    png = paths["png"] or Path(args.png)
    with OutputSet([png]) as outputs:
        draw(robot, outputs.path(png))
        outputs.commit()
    print(f"drawing: {png}")
    if found:
        raise RobotDescriptionError(f"{len(found)} problem(s) in {args.profile}")
    return 0
