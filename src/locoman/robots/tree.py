"""The limbs of a humanoid found from its kinematic tree alone, at the neutral configuration.

Rules (each can be overridden in the profile afterwards):

- the two **legs** end at the lowest leaf joints on either side of the sagittal plane (y > 0 is
  the left); a leg is the path from the root to its leaf;
- the two **arms** end at the leaves on either side with the longest path among the others; an
  arm is the path after the point where the two arms' paths part, at most `ARM_JOINTS` joints
  (a wrist has at most 3 joints); the joints beyond (fingers, grippers) are the **hand**;
- the **torso** is what the two arms' paths share below that point, the root excepted;
- the **head** is the path beyond the torso to the highest remaining leaf (none on a robot
  whose head is fixed to its torso);
- every joint in no limb is locked.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from locoman.errors import RobotDescriptionError
from locoman.robots.description import SIDES

ARM_JOINTS = 7  # shoulder (3), elbow (1 or 2), wrist (at most 3)


@dataclass(frozen=True)
class Limbs:
    """Joint names by limb (Pinocchio order along each chain), the links that end them and
    the joints to lock.

    Attributes:
        legs, arms: joints of each limb by side, root to tip.
        torso, head: joints of the trunk and of the neck (possibly none).
        locked: the joints in no limb (hands, grippers, extra sensors).
        foot, wrist: the last joint of each leg and arm, by side.
        hand: every joint beyond each wrist, by side (in ``locked``).
        head_end: the last joint of the head (of the torso when there is no head joint).
    """

    legs: dict[str, tuple[str, ...]]
    arms: dict[str, tuple[str, ...]]
    torso: tuple[str, ...]
    head: tuple[str, ...]
    locked: tuple[str, ...]
    foot: dict[str, str]
    wrist: dict[str, str]
    hand: dict[str, tuple[str, ...]]
    head_end: str


def _path(model: pin.Model, joint: int) -> list[int]:
    """Joints from the first one after the root (index 1) to ``joint``."""
    path = []
    while joint > 1:
        path.append(joint)
        joint = int(model.parents[joint])
    return path[::-1]


def subtree(model: pin.Model, joint: int) -> list[int]:
    """``joint`` and every joint below it."""
    out = [joint]
    for j in range(joint + 1, model.njoints):
        if int(model.parents[j]) in out:
            out.append(j)
    return out


def find_limbs(model: pin.Model) -> Limbs:
    """The limbs of a free-flyer ``model`` (the rules of the module docstring);
    RobotDescriptionError saying what is missing when the tree is not a humanoid's."""
    data = model.createData()
    pin.forwardKinematics(model, data, pin.neutral(model))
    position = {j: np.asarray(data.oMi[j].translation) for j in range(model.njoints)}
    parents = {int(model.parents[j]) for j in range(1, model.njoints)}
    leaves = [j for j in range(2, model.njoints) if j not in parents]
    names = [str(n) for n in model.names]

    def side_of(j: int) -> str:
        return "left" if position[j][1] > 0 else "right"

    def pick(candidates: list[int], key, what: str) -> dict[str, int]:
        chosen = {}
        for side in SIDES:
            mine = [j for j in candidates if side_of(j) == side]
            if not mine:
                raise RobotDescriptionError(f"no {what} found on the {side} side of the URDF tree")
            chosen[side] = min(mine, key=key)
        return chosen

    foot = pick(leaves, lambda j: position[j][2], "leg (a low leaf joint)")
    legs = {s: _path(model, j) for s, j in foot.items()}
    in_legs = {j for path in legs.values() for j in path}
    others = [j for j in leaves if j not in in_legs]
    tip = pick(others, lambda j: -len(_path(model, j)), "arm (a long chain)")
    paths = {s: _path(model, j) for s, j in tip.items()}
    shared = [j for j in paths["left"] if j in paths["right"]]
    arms = {s: [j for j in p if j not in shared][:ARM_JOINTS] for s, p in paths.items()}
    if min(len(a) for a in arms.values()) < 3:
        raise RobotDescriptionError("the arms found in the URDF tree have fewer than 3 joints")
    wrist = {s: a[-1] for s, a in arms.items()}
    hand = {s: [j for j in subtree(model, w) if j != w] for s, w in wrist.items()}
    in_arms = {j for a in arms.values() for j in a} | {j for h in hand.values() for j in h}
    rest = [j for j in others if j not in in_arms and set(shared) & set(_path(model, j))]
    head: list[int] = []
    if rest:
        top = max(rest, key=lambda j: position[j][2])
        head = [j for j in _path(model, top) if j not in shared]
        head = [j for j in head if model.joints[j].nq == 1]
    used = in_legs | in_arms | set(shared) | set(head)
    locked = [j for j in range(2, model.njoints) if j not in used]
    locked += [j for h in hand.values() for j in h]

    def named(js) -> tuple[str, ...]:
        return tuple(names[j] for j in js)

    return Limbs(
        legs={s: named(p) for s, p in legs.items()},
        arms={s: named(p) for s, p in arms.items()},
        torso=named(shared),
        head=named(head),
        locked=tuple(sorted(set(named(locked)), key=names.index)),
        foot={s: names[j] for s, j in foot.items()},
        wrist={s: names[j] for s, j in wrist.items()},
        hand={s: named(h) for s, h in hand.items()},
        head_end=names[head[-1] if head else shared[-1]],
    )
