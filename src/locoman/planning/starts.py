"""Where the planner's iterations start: zero links at the current configuration (the plain
Algorithm 1) and walking guesses of the chain (`Approach`) with half-sitting on their final
stance, in an order set by ``initial_guess``."""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np
import pinocchio as pin

from locoman.errors import UnknownChoice
from locoman.geometry import stance_midpoint, yaw_rotation
from locoman.planning.approach import Approach
from locoman.planning.chain import FootstepChain
from locoman.robots import Robot
from locoman.tasks import Obstacle, StepLimitsTask

GUESSES = ("auto", "walk", "straight", "none")
WALK_BEYOND = 0.3  # [m], goal stances farther away start from the walking guess


class Starts:
    """The initial points of a plan.

    Args:
        robot: the robot (its half-sitting posture is moved onto a guess's final stance).
        approach: the walking guesses.
        step_limits: the step limits a guess is clipped into.
        initial_guess: one of `GUESSES` (`FootstepPlanner` documents them).
    """

    def __init__(
        self, robot: Robot, approach: Approach, step_limits: StepLimitsTask, initial_guess: str
    ):
        if initial_guess not in GUESSES:
            raise UnknownChoice("initial guess", initial_guess, GUESSES)
        self.robot = robot
        self.approach = approach
        self.step_limits = step_limits
        self.initial_guess = initial_guess

    def __call__(
        self,
        chain: FootstepChain,
        q0: np.ndarray,
        stance: np.ndarray,
        target: np.ndarray,
        hand: str,
        obstacles: tuple[Obstacle, ...],
    ) -> Iterator[tuple[np.ndarray, np.ndarray]]:
        """Initial points to iterate from, in order, each made when the previous run ended
        unreachable: zero links at ``q0`` (Algorithm 1 from scratch) and the walking guesses
        (`Approach.walks`: the best walk, then near obstacles one that keeps the soles off
        them) with half-sitting moved onto their final stance. With ``initial_guess="auto"``
        the guesses come first when the goal stance lies more than `WALK_BEYOND` away;
        ``"none"`` uses zero links only, ``"walk"`` and ``"straight"`` the guesses only (zero
        links when no walk reaches a goal stance); ``"straight"`` plans its guess as if there
        were no obstacles."""
        scratch = (q0, np.zeros(0))
        if self.initial_guess == "none":
            yield scratch
            return
        seen = () if self.initial_guess == "straight" else obstacles
        goals = self.approach.goals(stance, target, hand, seen)
        routes = self.approach.walks(chain, stance, goals, seen) if goals.size else iter(())
        walks = (self.guess(chain, poses) for poses in routes)
        first = next(walks, None)
        if first is None:  # every stance near the target is blocked or cut off
            yield scratch
            return
        near = np.linalg.norm(goals[0][:2] - stance[:2]) <= WALK_BEYOND
        if self.initial_guess == "auto" and near:
            yield scratch
        yield first
        yield from walks
        if self.initial_guess == "auto" and not near:
            yield scratch

    def guess(self, chain: FootstepChain, poses: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The initial point of a walk: the links of footprints ``poses`` (k, 3), clipped into
        the step limits, and half-sitting on their final stance."""
        links = self.clip(chain, chain.links_from_footsteps(poses))
        final = chain.footsteps(links)
        return _moved_half_sitting(self.robot, stance_midpoint(final[-1], final[-2])), links

    def clip(self, chain: FootstepChain, links: np.ndarray) -> np.ndarray:
        """``links`` clipped into the step limits of their sides."""
        return self.step_limits.clip(links, chain.sides(links.size // 3)[2:])


def _moved_half_sitting(robot: Robot, stance: np.ndarray) -> np.ndarray:
    """Half-sitting (stance at the origin, facing +x) moved onto ``stance`` (x, y, yaw)."""
    q = robot.half_sitting()
    M = pin.SE3(yaw_rotation(float(stance[2])), np.array([stance[0], stance[1], 0.0]))
    q[:7] = pin.SE3ToXYZQUAT(M * pin.XYZQUATToSE3(q[:7]))
    return q
