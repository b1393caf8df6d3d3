"""Footstep and final-posture planning on the augmented robot (the paper's Algorithm 1).

Each iteration linearizes every task at the current point, solves the hierarchical QP for a
bounded step (joint and step limits and a trust region as hard bounds, the motion of the final
stance as a first row level) and integrates it on the configuration manifold. At a local
minimum (the hand error stops decreasing) with the hand error above tolerance, a virtual link
is added as a step in place, so that nothing jumps. A reached plan (every constraint holds, the
palm on the target) then tries one step less while it has a step in place last or more steps
than its final stance needs. The goal is unreachable when adding steps stops helping, when the
iteration cap is hit, at a fixed point short of a plan (a step that moves nothing), or at once
when it is out of range (too high, below the ground, too far, inside an obstacle). Iterations
start from zero links (the plain Algorithm 1) or from walking guesses of the chain
(`locoman.planning.approach`); the next start is tried when one fails.
"""

from __future__ import annotations

import time
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field, replace

import numpy as np
import pinocchio as pin

from locoman.errors import HqpError, InvalidInput, UnknownChoice
from locoman.geometry import Footstep, other_side, relative, stance_midpoint, wrap_angle
from locoman.hqp import Level, solve
from locoman.planning.approach import Approach
from locoman.planning.augmented import AugmentedRobot
from locoman.planning.chain import FootstepChain
from locoman.planning.initial_guess import WalkGuess
from locoman.planning.lock import LockedLinksTask
from locoman.planning.plan import Plan, RobotFrames
from locoman.planning.reach import reach_height
from locoman.planning.step_bound import fewest_steps
from locoman.robots import SIDES, Robot
from locoman.tasks import (
    AugmentedState,
    BoundTask,
    ComPolygonTask,
    DiscObstacle,
    FootprintSeparationTask,
    GazeTask,
    HandTask,
    JointLimitsTask,
    MinimumTask,
    NominalStepTask,
    Obstacle,
    ObstacleClearanceTask,
    PostureTask,
    Rows,
    SelfCollisionTask,
    SoleTask,
    StepLimitsTask,
    Task,
)
from locoman.tasks.both_hands import HANDS, BothHandsTask, hand_task
from locoman.tasks.hand import Orientation, validate_orientation, validate_point

GUESSES = ("auto", "walk", "straight", "none")
GAINS = {"hand": (1.0, 0.15), "gaze": (1.0, 0.3), "posture": (0.3, 0.5), "nominal_step": (0.3, 0.2)}
"""Gain and largest norm of an equality task's target change per iteration, by task name
(others: gain 1, no limit)."""
SOLE_POSITION_TOLERANCE = 1e-4  # [m]
SOLE_ROTATION_TOLERANCE = 1e-3  # [rad]
ORIENTATION_TOLERANCE = 1e-2  # [rad]
CONSTRAINT_TOLERANCE = 1e-4  # [m], slack of the inequality constraints in the final check
POLISH_BELOW = 10.0  # hand errors under this many tolerances drop gaze and posture levels
INSERTION_GAIN = 0.005  # [m], the least a new step must cut the hand error to be useful
USELESS_INSERTIONS = 2  # that many useless steps in a row: unreachable
WALK_BEYOND = 0.3  # [m], goal stances farther away start from the walking guess
MAX_REMOVALS = 4  # attempts at one step less per plan
REMOVAL_ITERATIONS = 15  # iterations an attempt may take to reach again
FIXED_POINT_STEP = 1e-7  # a step this small (every variable) short of a plan: stuck
SAFE_SOLE_SLACK = 10.0  # an intermediate state handed over at a deadline: soles within 1 mm


@dataclass(frozen=True)
class TrustRegion:
    """Largest change of each variable in one iteration.

    Attributes:
        base_translation: [m]. base_rotation: [rad]. joint: [rad].
        step_translation: dx, dy of a virtual link [m]. step_rotation: its dyaw [rad].
        stance_translation, stance_rotation: motion of each final footprint [m], [rad]; the
            links add up along the chain, so this bound is a row level of its own, first.
        stance_shrink_below: hand error under which the stance bound shrinks in proportion [m].
        stance_floor: the smallest fraction it shrinks to.
    """

    base_translation: float = 0.3
    base_rotation: float = 0.3
    joint: float = 0.3
    step_translation: float = 0.2
    step_rotation: float = 0.2
    stance_translation: float = 0.15
    stance_rotation: float = 0.15
    stance_shrink_below: float = 0.1
    stance_floor: float = 0.2

    def vector(self, nv: int, n_links: int) -> np.ndarray:
        """(nv + 3k,) bound on ``|dx|``."""
        robot = np.full(nv, self.joint)
        robot[:3] = self.base_translation
        robot[3:6] = self.base_rotation
        link = [self.step_translation, self.step_translation, self.step_rotation]
        return np.concatenate([robot, np.tile(link, n_links)])

    def stance(self, hand_error: float) -> np.ndarray:
        """(6,) bound on the motion (x, y, yaw) of each of the two final footprints."""
        scale = float(np.clip(hand_error / self.stance_shrink_below, self.stance_floor, 1.0))
        limit = [self.stance_translation, self.stance_translation, self.stance_rotation]
        return scale * np.tile(limit, 2)


@dataclass
class _Run:
    """One planning run: the augmented robot, its task levels, the history of the chain."""

    aug: AugmentedRobot
    hand: HandTask | BothHandsTask
    obstacles: ObstacleClearanceTask
    levels: list[list[Task]]
    history: list[np.ndarray] = field(default_factory=list)
    locked: int = 0  # the first links, held fixed (footprints the feet are moving to)

    @property
    def row_tasks(self) -> list[Task]:
        """Every task that gives QP rows (not bounds)."""
        return [t for level in self.levels for t in level if not isinstance(t, BoundTask)]


Values = dict[Task, tuple[np.ndarray, np.ndarray]]


class FootstepPlanner:
    """Plans footsteps and the final posture that bring a palm point to a target.

    Args:
        robot: the robot.
        max_iterations: cap on Gauss-Newton iterations from one initial point.
        hand_tolerance: largest distance of the palm point to the target of a reached plan [m].
        com_margin: smallest distance of the CoM projection to the final support polygon's
            boundary [m].
        self_collision_distance: smallest distance between two robot bodies [m].
        footprint_gap: smallest gap between consecutive footprints' inner edges [m].
        obstacle_margin: smallest clearance of a footprint from an obstacle [m].
        step_margin: (distance [m], angle [rad]) the robot's step limits shrink by, so that
            a step executed with a little slip still keeps within them.
        max_walk_distance: targets farther than this from the current stance (horizontally)
            are unreachable at once [m].
        max_steps: most steps of a plan.
        initial_guess: ``"auto"`` (a walking guess of the chain when the goal stance lies more
            than 0.3 m away, else zero links; the next start when one fails), ``"walk"``
            (the guesses only), ``"straight"`` (the guess walking straight to the goal stance,
            obstacles ignored: a comparison for obstacles in the way) or ``"none"`` (zero links
            only: the plain Algorithm 1).
        stall_ratio: a local minimum is an iteration that cuts the hand error by less than
            this fraction.
        trust_region: per-iteration step bounds (default `TrustRegion()`).
        backend: HQP backend of `locoman.hqp.solve`. DAQP's hierarchical mode by default: with
            many links (n = 38 + 3k) it is up to ten times faster than the cascade, and a step
            needs no certificate since every iterate is checked on the nonlinear tasks.
        fallback_backend: backend tried when ``backend`` fails on a step (None: fail).
    """

    def __init__(
        self,
        robot: Robot,
        *,
        max_iterations: int = 300,
        hand_tolerance: float = 0.001,
        com_margin: float = 0.02,
        self_collision_distance: float = 0.01,
        footprint_gap: float = 0.01,
        obstacle_margin: float = 0.02,
        step_margin: tuple[float, float] = (0.0, 0.0),
        max_walk_distance: float = 10.0,
        max_steps: int = 60,
        initial_guess: str = "auto",
        stall_ratio: float = 0.03,
        trust_region: TrustRegion | None = None,
        backend: str = "daqp",
        fallback_backend: str | None = "cascade",
    ):
        for name, value in (
            ("hand_tolerance", hand_tolerance),
            ("max_walk_distance", max_walk_distance),
            ("stall_ratio", stall_ratio),
        ):
            if not (np.isfinite(value) and value > 0):
                raise InvalidInput(f"{name} must be a positive number, got {value}")
        for name, count in (("max_iterations", max_iterations), ("max_steps", max_steps)):
            if not (isinstance(count, int) and count > 0):
                raise InvalidInput(f"{name} must be a positive integer, got {count!r}")
        if initial_guess not in GUESSES:
            raise UnknownChoice("initial guess", initial_guess, GUESSES)
        self.robot = robot
        self.max_iterations = max_iterations
        self.hand_tolerance = float(hand_tolerance)
        self.max_walk_distance = float(max_walk_distance)
        self.max_steps = max_steps
        self.initial_guess = initial_guess
        self.stall_ratio = float(stall_ratio)
        self.trust_region = TrustRegion() if trust_region is None else trust_region
        self.backend = backend
        self.fallback_backend = fallback_backend
        desc = robot.description
        self.sole = desc.sole
        self.obstacle_margin = float(obstacle_margin)
        self.joint_limits = JointLimitsTask(robot)
        self.step_limits = StepLimitsTask(desc.step_limits.shrunk(*step_margin))
        self.com = ComPolygonTask(desc.sole, margin=com_margin)
        self.self_collision = SelfCollisionTask(robot, d_min=self_collision_distance)
        self.separation = FootprintSeparationTask(desc.sole, gap=footprint_gap)
        self.soles = [SoleTask(robot, side) for side in SIDES]
        self.posture = PostureTask(robot)
        robot.forward(robot.half_sitting())
        feet = [robot.data.oMf[robot.frame_id(robot.sole_frame(s))].translation for s in SIDES]
        self.width = float(np.linalg.norm(feet[0][:2] - feet[1][:2]))
        self.nominal_step = NominalStepTask(width=self.width)
        # a stance's footprints reach this far from its centre, plus margins
        clearance = float(np.hypot(self.sole.length / 2, (self.width + self.sole.width) / 2))
        self.approach = Approach(
            WalkGuess(
                desc.step_limits,
                width=self.width,
                free=float(np.hypot(self.sole.length, self.sole.width)) / 2 + self.obstacle_margin,
            ),
            clearance=clearance + self.obstacle_margin + 0.03,
        )
        self.reach_height = {side: reach_height(robot, side) for side in SIDES}
        self.reach_height["both"] = min(self.reach_height.values())

    # -- public API ------------------------------------------------------------------------
    def plan(
        self,
        target: Sequence[float] | np.ndarray,
        *,
        hand: str = "right",
        obstacles: Sequence[Obstacle] = (),
        orientation: Orientation = None,
        q_start: np.ndarray | None = None,
        support: str | None = None,
    ) -> Plan:
        """Footsteps and final posture that put the ``hand``'s palm point on ``target``.

        Args:
            target: (3,) palm point target in the world [m].
            hand: ``left``, ``right`` or ``both`` (`BothHandsTask`: ``target`` is then the
                palms' midpoint, and no orientation can be asked).
            obstacles: ground obstacles that no footprint may touch.
            orientation: None, ``"palm_down"`` (the hand points at the ground) or a (3, 3)
                rotation of the palm frame.
            q_start: current configuration, both soles flat on the ground (half-sitting when
                None).
            support: current support foot (footprint 0, it does not move). Default: the right
                foot when the target lies more than 45 degrees to the left of the current
                heading (the left foot steps first, turning left), the left foot when more
                than 45 degrees to the right, else the foot opposite to the hand (the left
                one for both hands).

        Returns:
            a `Plan`; ``status`` is ``"unreachable"`` with a one-line ``reason`` when no plan
            satisfies every constraint (its footsteps are then the current feet only).

        Raises:
            InvalidInput: a malformed target, hand, obstacle, orientation, q_start or support.
        """
        t0 = time.perf_counter()
        p_target = validate_point(target, "target")
        if hand not in HANDS:
            raise UnknownChoice("hand", hand, HANDS)
        q0 = self._validate_start(q_start)
        feet = self._feet(q0)
        stance = stance_midpoint(feet["left"], feet["right"])
        if support is None:
            support = _default_support(stance, p_target, hand)
        elif support not in SIDES:
            raise UnknownChoice("support", support, SIDES)
        chain = FootstepChain(
            support=feet[support], other=feet[other_side(support)], support_side=support
        )
        run = self._run(chain, p_target, hand, obstacles, orientation)
        ground = run.obstacles.obstacles
        reason = self._out_of_range(p_target, hand, stance, ground, feet)
        if reason:
            return self._unreachable(run, reason, q0, 0, t0)
        failed: list[Plan] = []
        done = 0
        for q, links in self._starts(run, q0, stance, p_target, hand, ground):
            run.history = []
            plan = self._iterate(run, q, links, q0, t0, done)
            if plan.reached:
                return plan
            failed.append(plan)
            done = plan.iterations
        return replace(failed[0], iterations=done, timing_ms=failed[-1].timing_ms)

    def resume(
        self,
        q: np.ndarray,
        links: np.ndarray,
        chain: FootstepChain,
        target: Sequence[float] | np.ndarray,
        *,
        hand: str = "right",
        obstacles: Sequence[Obstacle] = (),
        orientation: Orientation = None,
        locked: int = 0,
        deadline: float = np.inf,
    ) -> Plan:
        """Algorithm 1 warm-started from ``(q, links)`` on ``chain`` (a replan).

        Args:
            q, links: the previous solution (final configuration, (3k,) links).
            chain: the root of the chain (current feet, support side).
            target, hand, obstacles, orientation: as in `plan`.
            locked: the first ``locked`` links do not move, and are never removed.
            deadline: `time.perf_counter` time [s] after which iterating stops: the last
                reached point if any, else the last iterate (past the start) where every
                constraint held, with ``status == "timeout"`` (the palm not yet on the
                target), else unreachable.
        """
        t0 = time.perf_counter()
        p_target = validate_point(target, "target")
        if hand not in HANDS:
            raise UnknownChoice("hand", hand, HANDS)
        run = self._run(chain, p_target, hand, obstacles, orientation, locked=locked)
        feet = {chain.support_side: chain.support, other_side(chain.support_side): chain.other}
        stance = stance_midpoint(feet["left"], feet["right"])
        reason = self._out_of_range(p_target, hand, stance, run.obstacles.obstacles, feet)
        if reason:
            return self._unreachable(run, reason, q, 0, t0)
        return self._iterate(run, q, np.asarray(links, dtype=float), q, t0, 0, deadline)

    def _run(
        self,
        chain: FootstepChain,
        target: np.ndarray,
        hand: str,
        obstacles: Sequence[Obstacle],
        orientation: Orientation,
        *,
        locked: int = 0,
    ) -> _Run:
        """The task levels for a palm ``target`` on the augmented robot of ``chain``."""
        R_target = validate_orientation(orientation)
        clearance = ObstacleClearanceTask(
            self.sole, obstacles=obstacles, margin=self.obstacle_margin
        )
        task = hand_task(self.robot, hand, target=target, orientation=R_target)
        bounds: list[Task] = [self.joint_limits, self.step_limits]
        if locked:
            bounds.append(LockedLinksTask(locked))
        levels: list[list[Task]] = [
            bounds,
            [self.com],
            [self.self_collision],
            [self.separation, clearance],
            list(self.soles),
            [task],
            *self._gaze(target),
            [self.posture, self.nominal_step],
        ]
        return _Run(AugmentedRobot(self.robot, chain), task, clearance, levels, locked=locked)

    def _gaze(self, target: np.ndarray) -> list[list[Task]]:
        """The gaze level, on a robot with a neck; none on one whose cameras sit on the
        torso, which only bending the trunk would aim, the trunk the reach needs (G1: a
        ground ball unreachable with it, reached in 13 iterations without)."""
        if not self.robot.description.groups.get("head"):
            return []
        return [[GazeTask(self.robot, target=target)]]

    # -- input -------------------------------------------------------------------------------
    def _validate_start(self, q_start: np.ndarray | None) -> np.ndarray:
        robot = self.robot
        if q_start is None:
            return robot.half_sitting()
        q = np.asarray(q_start, dtype=float)
        if q.shape != (robot.nq,) or not np.all(np.isfinite(q)):
            raise InvalidInput(f"q_start must be {robot.nq} finite numbers, got shape {q.shape}")
        if np.any(q[7:] < robot.lower_limits) or np.any(q[7:] > robot.upper_limits):
            raise InvalidInput("q_start violates the joint limits")
        q = q.copy()
        q[3:7] /= np.linalg.norm(q[3:7])
        robot.forward(q)
        for side in SIDES:
            M = robot.data.oMf[robot.frame_id(robot.sole_frame(side))]
            if abs(M.translation[2]) > 1e-3 or M.rotation[2, 2] < 1 - 1e-6:
                tilt = float(np.arccos(min(1.0, M.rotation[2, 2])))
                raise InvalidInput(
                    f"q_start must stand with both soles flat on the ground; the {side} sole is "
                    f"at z = {M.translation[2]:.4f} m, tilted {tilt:.4f} rad"
                )
        return q

    def _feet(self, q: np.ndarray) -> dict[str, np.ndarray]:
        """Footprint poses (x, y, yaw) of the soles at ``q``."""
        self.robot.forward(q)
        feet = {}
        for side in SIDES:
            M = self.robot.data.oMf[self.robot.frame_id(self.robot.sole_frame(side))]
            yaw = np.arctan2(M.rotation[1, 0], M.rotation[0, 0])
            feet[side] = np.array([M.translation[0], M.translation[1], yaw])
        return feet

    def _out_of_range(
        self,
        target: np.ndarray,
        hand: str,
        stance: np.ndarray,
        obstacles: tuple[Obstacle, ...],
        feet: dict[str, np.ndarray],
    ) -> str:
        """One line when the goal is out of range for sure, else ``""``."""
        if target[2] < 0:
            return f"target is below the ground (z = {target[2]:.3f} m)"
        top = self.reach_height[hand]
        if target[2] > top:
            return (
                f"target height {target[2]:.2f} m is above the reach of the {hand} palm "
                f"({top:.2f} m)"
            )
        distance = float(np.linalg.norm(target[:2] - stance[:2]))
        if distance > self.max_walk_distance:
            return (
                f"target is {distance:.1f} m away, beyond the maximum walking distance "
                f"{self.max_walk_distance:.1f} m"
            )
        for i, o in enumerate(obstacles):  # a palm reaches over a low obstacle, not a tall one
            name = f"{o.label or f'obstacle {i}'} ({_describe(o)})"
            if o.tall and o.signed_distance(target[None, :2])[0] <= 0:
                return f"target ({target[0]:.2f}, {target[1]:.2f}) lies inside {name}"
            for side, pose in feet.items():
                if o.clearance(pose, self.sole)[0] < 0:
                    return f"the current {side} foot overlaps {name}"
        return ""

    # -- initial point -------------------------------------------------------------------------
    def _starts(
        self,
        run: _Run,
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
        chain = run.aug.chain
        routes = self.approach.walks(chain, stance, goals, seen) if goals.size else iter(())
        walks = (self._guess(chain, poses) for poses in routes)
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

    def _guess(self, chain: FootstepChain, poses: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The initial point of a walk: the links of footprints ``poses`` (k, 3), clipped into
        the step limits, and half-sitting on their final stance."""
        links = self._clip(chain, chain.links_from_footsteps(poses))
        final = chain.footsteps(links)
        return _moved_half_sitting(self.robot, stance_midpoint(final[-1], final[-2])), links

    def _clip(self, chain: FootstepChain, links: np.ndarray) -> np.ndarray:
        """``links`` clipped into the step limits of their sides."""
        return self.step_limits.clip(links, chain.sides(links.size // 3)[2:])

    # -- iterations ------------------------------------------------------------------------------
    def _iterate(
        self,
        run: _Run,
        q: np.ndarray,
        links: np.ndarray,
        q0: np.ndarray,
        t0: float,
        done: int,
        deadline: float = np.inf,
    ) -> Plan:
        """Algorithm 1 from ``(q, links)``; ``done`` iterations were spent before this run;
        stops at ``deadline`` (`resume`)."""
        aug = run.aug
        e_previous = np.inf
        insertions: list[float] = []  # hand error when each link was added
        useless = 0
        best: tuple[np.ndarray, np.ndarray] | None = None  # the last reached point
        safe: tuple[np.ndarray, np.ndarray] | None = None  # the last iterate within constraints
        removals, removed_at = 0, done
        stuck = False
        for iteration in range(done + 1, done + self.max_iterations + 1):
            state = aug.state(q, links)
            run.history.append(state.footsteps.copy())
            values = {task: task.evaluate(state) for task in run.row_tasks}
            e = run.hand.position_error(state)
            if time.perf_counter() > deadline:
                return self._late(run, best, safe, q0, iteration - 1, t0)
            late = deadline < np.inf and iteration > done + 1
            if late and not self._violations(run, values, sole_slack=SAFE_SOLE_SLACK):
                safe = (q, links)
            if not self._unmet(run, state, values):
                best = (q, links)
                if removals < MAX_REMOVALS and self._removable(state, run.locked):
                    removals, removed_at = removals + 1, iteration
                    links, e_previous = links[:-3], np.inf
                    continue
                return self._reached(run, state, iteration, t0)
            stalled = e > (1.0 - self.stall_ratio) * e_previous and e > self.hand_tolerance
            if best is not None:  # trying one step less: back to the last plan if it fails
                if stalled or iteration - removed_at > REMOVAL_ITERATIONS:
                    return self._reached(run, aug.state(*best), iteration, t0)
            elif stalled:
                useless = useless + 1 if insertions and e > insertions[-1] - INSERTION_GAIN else 0
                k = state.n_links
                if useless >= USELESS_INSERTIONS or k >= self.max_steps:
                    why = "adding steps stopped helping" if useless else "the most steps allowed"
                    return self._unreachable(
                        run,
                        f"{why}: the {run.hand.side} palm stays {e:.3f} m from the target "
                        f"with {k} steps",
                        q0,
                        iteration,
                        t0,
                    )
                insertions.append(e)
                links, e_previous = self._clip(aug.chain, aug.chain.step_in_place(links)), np.inf
                continue
            try:
                dx = self._step(run, state, values)
            except HqpError as err:
                return self._unreachable(run, f"the QP solver failed: {err}", q0, iteration, t0)
            stuck = float(np.max(np.abs(dx), initial=0.0)) < FIXED_POINT_STEP
            if stuck:  # every later iteration would repeat this one
                break
            q, links = aug.integrate(q, links, dx)
            q, links = self.robot.clip_to_limits(q), self._clip(aug.chain, links)
            e_previous = e
        if stuck and deadline < np.inf:
            return self._late(run, best, safe, q0, iteration, t0)
        if best is not None:
            return self._reached(run, aug.state(*best), iteration, t0)
        state = aug.state(q, links)
        unmet = self._unmet(run, state, {t: t.evaluate(state) for t in run.row_tasks})
        why = (
            f"stuck at a fixed point after {iteration - done} iterations"
            if stuck
            else f"no convergence within {self.max_iterations} iterations"
        )
        return self._unreachable(run, f"{why} ({'; '.join(unmet)})", q0, iteration, t0)

    def _removable(self, state: AugmentedState, locked: int) -> bool:
        """True when a reached plan should try one step less: its last step is a step in
        place, or it has more than one step above the fewest its final stance allows (never
        one of the first ``locked`` links)."""
        if state.n_links <= locked:
            return False
        step = relative(state.footsteps[-3], state.footsteps[-1])
        if np.linalg.norm(step[:2]) < 0.01 and abs(step[2]) < 0.02:
            return True
        start = stance_midpoint(state.footsteps[0], state.footsteps[1])
        final = stance_midpoint(state.footsteps[-1], state.footsteps[-2])
        return state.n_links > fewest_steps(start, final, self.step_limits.limits_left) + 1

    def _step(self, run: _Run, state: AugmentedState, values: Values) -> np.ndarray:
        """Augmented step: the HQP of the levels' linearized rows under the bounds."""
        e = run.hand.position_error(state)
        trust = self.trust_region.vector(state.nv, state.n_links)
        lb, ub = -trust, trust.copy()
        levels = []
        if state.n_links:  # the links add up: bound the final stance's motion as rows
            stance = self.trust_region.stance(e)
            J = state.augment(np.zeros((6, state.nv)), state.footstep_jacobians[-2:].reshape(6, -1))
            levels.append(Level(J, -stance, stance, name="stance_trust"))
        polish = e < POLISH_BELOW * self.hand_tolerance
        last = run.levels.index([run.hand]) + 1 if polish else None
        for tasks in run.levels[:last]:
            rows = []
            for task in tasks:
                if isinstance(task, BoundTask):
                    idx, lo, hi = task.step_bounds(state)
                    lb[idx] = np.maximum(lb[idx], lo)
                    ub[idx] = np.minimum(ub[idx], hi)
                    continue
                gain, limit = GAINS.get(task.name, (1.0, np.inf))
                r = task.rows(state, *values[task])
                if r.size:
                    rows.append(_scaled(r, gain, limit) if task.equality else r)
            if rows:
                levels.append(
                    Level(
                        np.vstack([r.A for r in rows]),
                        np.concatenate([r.lower for r in rows]),
                        np.concatenate([r.upper for r in rows]),
                        name="+".join(t.name for t in tasks),
                    )
                )
        ub = np.maximum(ub, lb)
        try:
            return np.asarray(solve(levels, lb=lb, ub=ub, backend=self.backend).x)
        except HqpError:
            if self.fallback_backend is None:
                raise
            return np.asarray(solve(levels, lb=lb, ub=ub, backend=self.fallback_backend).x)

    def _unmet(self, run: _Run, state: AugmentedState, values: Values) -> list[str]:
        """What keeps the state from being a reached plan (empty when it is one)."""
        unmet = []
        e = run.hand.position_error(state)
        if e > self.hand_tolerance:
            unmet.append(f"hand error {e * 1000:.1f} mm")
        if run.hand.orientation is not None:
            e_rot = float(np.linalg.norm(values[run.hand][0][3:]))
            if e_rot > ORIENTATION_TOLERANCE:
                unmet.append(f"hand orientation error {e_rot:.3f} rad")
        return unmet + self._violations(run, values)

    def _violations(self, run: _Run, values: Values, *, sole_slack: float = 1.0) -> list[str]:
        """The constraints (soles on their footprints within ``sole_slack`` times their
        tolerances, inequalities) that the state violates."""
        unmet = []
        for sole in self.soles:
            err = values[sole][0]
            off = float(np.linalg.norm(err[:3]))
            turn = float(np.linalg.norm(err[3:]))
            if (
                off > sole_slack * SOLE_POSITION_TOLERANCE
                or turn > sole_slack * SOLE_ROTATION_TOLERANCE
            ):
                unmet.append(f"{sole.side} sole off its footprint by {off * 1000:.2f} mm")
        for task in run.row_tasks:
            if isinstance(task, MinimumTask):
                f = values[task][0]
                if f.size and f.min() < task.minimum - CONSTRAINT_TOLERANCE:
                    unmet.append(f"{task.what} {f.min():.4f} m < {task.minimum:.3f} m")
        return unmet

    # -- results ---------------------------------------------------------------------------------
    def _reached(self, run: _Run, state: AugmentedState, iterations: int, t0: float) -> Plan:
        return Plan(
            status="reached",
            reason="",
            target=run.hand.target.copy(),
            hand=run.hand.side,
            orientation=run.hand.orientation,
            footsteps=[
                Footstep.at(side, pose)
                for side, pose in zip(state.sides, state.footsteps, strict=True)
            ],
            final_q=state.q.copy(),
            hand_error=run.hand.position_error(state),
            com_margin=self.com.com_margin(state),
            com=state.p_world_com.copy(),
            iterations=iterations,
            timing_ms=(time.perf_counter() - t0) * 1000,
            frames=RobotFrames.of(self.robot, run.hand.side),
            history=run.history,
            obstacles=run.obstacles.obstacles,
        )

    def _late(
        self,
        run: _Run,
        best: tuple[np.ndarray, np.ndarray] | None,
        safe: tuple[np.ndarray, np.ndarray] | None,
        q0: np.ndarray,
        iterations: int,
        t0: float,
    ) -> Plan:
        """The plan at the deadline: the last reached point, else the last iterate past the
        start that violated no constraint (``status == "timeout"``), else unreachable."""
        if best is not None:
            return self._reached(run, run.aug.state(*best), iterations, t0)
        if safe is None:
            why = f"out of time after {iterations} iterations, with no iterate within constraints"
            return self._unreachable(run, why, q0, iterations, t0)
        state = run.aug.state(*safe)
        e = run.hand.position_error(state)
        why = f"out of time after {iterations} iterations, the palm {e * 1000:.1f} mm away"
        return replace(self._reached(run, state, iterations, t0), status="timeout", reason=why)

    def _unreachable(
        self, run: _Run, reason: str, q0: np.ndarray, iterations: int, t0: float
    ) -> Plan:
        plan = self._reached(run, run.aug.state(q0, np.zeros(0)), iterations, t0)
        return replace(plan, status="unreachable", reason=reason)

    def __repr__(self) -> str:
        return (
            f"FootstepPlanner({self.robot!r}, hand_tolerance={self.hand_tolerance} m, "
            f"com_margin={self.com.minimum} m, max_iterations={self.max_iterations}, "
            f"initial_guess={self.initial_guess!r})"
        )


def _default_support(stance: np.ndarray, target: np.ndarray, hand: str) -> str:
    """The support foot: the one away from a turn over 45 degrees, else opposite the hand."""
    to_target = target[:2] - stance[:2]
    bearing = wrap_angle(float(np.arctan2(to_target[1], to_target[0]) - stance[2]))
    if bearing > np.pi / 4:
        return "right"
    if bearing < -np.pi / 4:
        return "left"
    return other_side(hand) if hand in SIDES else "left"


def _scaled(rows: Rows, gain: float, limit: float) -> Rows:
    """Equality rows ``A dx = -e`` as ``A dx = -gain e``, that target's norm clamped to
    ``limit`` (a bounded task step per iteration)."""
    target = gain * rows.lower
    norm = float(np.linalg.norm(target))
    if norm > limit:
        target *= limit / norm
    return Rows(rows.A, target, target)


def _describe(o: Obstacle) -> str:
    if isinstance(o, DiscObstacle):
        return f"disc at ({o.x:.2f}, {o.y:.2f}), radius {o.radius:.2f} m"
    return f"polygon of {len(o.vertices)} vertices"


def _moved_half_sitting(robot: Robot, stance: np.ndarray) -> np.ndarray:
    """Half-sitting (stance at the origin, facing +x) moved onto ``stance`` (x, y, yaw)."""
    q = robot.half_sitting()
    c, s = np.cos(stance[2]), np.sin(stance[2])
    R = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    M = pin.SE3(R, np.array([stance[0], stance[1], 0.0]))
    q[:7] = pin.SE3ToXYZQUAT(M * pin.XYZQUATToSE3(q[:7]))
    return q
