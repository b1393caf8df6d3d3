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
from collections.abc import Sequence
from dataclasses import dataclass, field, replace

import numpy as np

from locoman.checks import validate_point
from locoman.errors import HqpError, InvalidInput, UnknownChoice
from locoman.geometry import other_side, stance_midpoint
from locoman.planning.approach import Approach, GraspStance, grasp_stance_task
from locoman.planning.augmented import AugmentedRobot
from locoman.planning.chain import FootstepChain
from locoman.planning.entry import default_support, out_of_range, sole_poses, validate_start
from locoman.planning.hierarchy import Hierarchy, Tolerances, TrustRegion, Values
from locoman.planning.initial_guess import WalkGuess
from locoman.planning.lock import LockedLinksTask
from locoman.planning.plan import Plan, RobotFrames
from locoman.planning.prune import removable
from locoman.planning.reach import reach_height
from locoman.planning.starts import Starts
from locoman.robots import SIDES, Robot
from locoman.tasks import (
    AugmentedState,
    ComPolygonTask,
    FootprintSeparationTask,
    GazeTask,
    JointLimitsTask,
    NominalStepTask,
    Obstacle,
    ObstacleClearanceTask,
    PostureTask,
    SelfCollisionTask,
    SoleTask,
    StepLimitsTask,
    Task,
)
from locoman.tasks.both_hands import HANDS, hand_task
from locoman.tasks.hand import Orientation, validate_orientation
from locoman.threads import limit_blas_threads_once

INSERTION_GAIN = 0.005  # [m], the least a new step must cut the hand error to be useful
USELESS_INSERTIONS = 2  # that many useless steps in a row: unreachable
MAX_REMOVALS = 4  # attempts at one step less per plan
REMOVAL_ITERATIONS = 15  # iterations an attempt may take to reach again
FIXED_POINT_STEP = 1e-7  # a step this small (every variable) short of a plan: stuck
STAGGER = 0.5  # a stance whose front foot leads by more than this share of dx_hi: it supports

Point = tuple[np.ndarray, np.ndarray]
"""A point of the iterations: (q, links)."""


@dataclass
class _Progress:
    """What `FootstepPlanner._iterate` carries from one iteration to the next.

    Attributes:
        removed_at: iteration of the last attempt at one step less (the run's start before).
        e_previous: hand error of the previous iteration [m] (inf after a change of links).
        insertions: hand error when each link was added [m].
        useless: links added in a row that cut the hand error by less than `INSERTION_GAIN`.
        removals: attempts at one step less so far.
        best: the last reached point. safe: the last iterate within every constraint.
    """

    removed_at: int
    e_previous: float = np.inf
    insertions: list[float] = field(default_factory=list)
    useless: int = 0
    removals: int = 0
    best: Point | None = None
    safe: Point | None = None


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
        joint_margin: the joint limits of the final posture shrink by this much [rad], so that
            the controller, whose posture reference keeps this far inside the limits, gets
            the plan's posture itself as its reference and has room about it (a final posture
            on a limit, its reference clipped off it, left the hand task singular in the
            freedom the limits leave: the arm chattered at period 2, docs/reliability.md).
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
        joint_margin: float = 0.0,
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
        limit_blas_threads_once()
        self.robot = robot
        self.max_iterations = max_iterations
        self.hand_tolerance = float(hand_tolerance)
        self.max_walk_distance = float(max_walk_distance)
        self.max_steps = max_steps
        self.stall_ratio = float(stall_ratio)
        self.trust_region = TrustRegion() if trust_region is None else trust_region
        self.backend = backend
        self.fallback_backend = fallback_backend
        desc = robot.description
        self.sole = desc.sole
        self.obstacle_margin = float(obstacle_margin)
        self.joint_limits = JointLimitsTask(robot)
        if not (np.isfinite(joint_margin) and joint_margin >= 0):
            raise InvalidInput(f"joint_margin must be >= 0 rad, got {joint_margin}")
        if joint_margin > 0:
            q_half = robot.half_sitting()[7:]  # the start stays inside
            self.joint_limits.set_target(
                (
                    np.minimum(robot.lower_limits + joint_margin, q_half),
                    np.maximum(robot.upper_limits - joint_margin, q_half),
                )
            )
        self.step_limits = StepLimitsTask(desc.step_limits.shrunk(*step_margin))
        self.stagger = STAGGER * desc.step_limits.dx[1]  # [m] (`default_support`)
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
        self.starts = Starts(robot, self.approach, self.step_limits, initial_guess)
        self.tolerances = Tolerances(hand=self.hand_tolerance)
        self.reach_height = {side: reach_height(robot, side) for side in SIDES}
        self.reach_height["both"] = min(self.reach_height.values())
        self._frames: dict[str, RobotFrames] = {}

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
        grasp_stance: GraspStance | None = None,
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
            support: current support foot (footprint 0, it does not move). Default: the front
                foot when one foot stands more than `STAGGER` of the longest step ahead of
                the other (the rear foot steps first), else the right foot when the target
                lies more than 45 degrees to the left of the current heading (the left foot
                steps first, turning left), the left foot when more than 45 degrees to the
                right, else the foot opposite to the hand (the left one for both hands).
            grasp_stance: what the final stance must allow (`GraspStance`; None: any).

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
        q0 = validate_start(self.robot, q_start)
        feet = sole_poses(self.robot, q0)
        stance = stance_midpoint(feet["left"], feet["right"])
        if support is None:
            support = default_support(stance, p_target, hand, feet, self.stagger)
        elif support not in SIDES:
            raise UnknownChoice("support", support, SIDES)
        chain = FootstepChain(
            support=feet[support], other=feet[other_side(support)], support_side=support
        )
        run = self._run(chain, p_target, hand, obstacles, orientation, grasp_stance)
        ground = run.obstacles.obstacles
        reason = self._out_of_range(p_target, hand, stance, ground, feet)
        if reason:
            return run.unreachable(reason, q0, 0, t0)
        failed: list[Plan] = []
        done = 0
        for q, links in self.starts(run.aug.chain, q0, stance, p_target, hand, ground):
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
        grasp_stance: GraspStance | None = None,
    ) -> Plan:
        """Algorithm 1 warm-started from ``(q, links)`` on ``chain`` (a replan).

        Args:
            q, links: the previous solution (final configuration, (3k,) links).
            chain: the root of the chain (current feet, support side).
            target, hand, obstacles, orientation, grasp_stance: as in `plan`.
            locked: the first ``locked`` links do not move, and are never removed.
            deadline: `time.perf_counter` time [s] after which iterating stops: the last
                reached point if any, else the last iterate (past the start) where every
                constraint held, with ``status == "timeout"`` (the palm not yet on the
                target), else unreachable.

        Without a deadline, a fixed point short of a plan only by the obstacle clearance
        (rows no step within the limits can mend) is returned with ``status == "stuck"``:
        the replanner judges it against the current plan (docs/reliability.md, class 62).
        """
        t0 = time.perf_counter()
        p_target = validate_point(target, "target")
        if hand not in HANDS:
            raise UnknownChoice("hand", hand, HANDS)
        run = self._run(chain, p_target, hand, obstacles, orientation, grasp_stance, locked=locked)
        feet = {chain.support_side: chain.support, other_side(chain.support_side): chain.other}
        stance = stance_midpoint(feet["left"], feet["right"])
        reason = self._out_of_range(p_target, hand, stance, run.obstacles.obstacles, feet)
        if reason:
            return run.unreachable(reason, q, 0, t0)
        links = np.asarray(links, dtype=float)
        return self._iterate(run, q, links, q, t0, 0, deadline, keep_stuck=True)

    def _run(
        self,
        chain: FootstepChain,
        target: np.ndarray,
        hand: str,
        obstacles: Sequence[Obstacle],
        orientation: Orientation,
        grasp_stance: GraspStance | None,
        *,
        locked: int = 0,
    ) -> Hierarchy:
        """The hierarchy for a palm ``target`` on the augmented robot of ``chain``."""
        R_target = validate_orientation(orientation)
        stand = grasp_stance_task(target, hand, grasp_stance)
        clearance = ObstacleClearanceTask(
            self.sole, obstacles=obstacles, margin=self.obstacle_margin, locked=locked
        )
        task = hand_task(self.robot, hand, target=target, orientation=R_target)
        bounds: list[Task] = [self.joint_limits, self.step_limits]
        if locked:
            bounds.append(LockedLinksTask(locked))
        levels: list[list[Task]] = [
            bounds,
            [self.com],
            [self.self_collision],
            [self.separation, clearance, *([stand] if stand else [])],
            list(self.soles),
            [task],
            *self._gaze(target),
            [self.posture, self.nominal_step],
        ]
        aug = AugmentedRobot(self.robot, chain)
        if hand not in self._frames:  # the same for every plan with this hand
            self._frames[hand] = RobotFrames.of(self.robot, hand)
        parts = (aug, task, clearance, self.soles, self.com, levels, self.tolerances)
        return Hierarchy(*parts, self._frames[hand], locked=locked, stance=stand)

    def _gaze(self, target: np.ndarray) -> list[list[Task]]:
        """The gaze level, on a robot with a neck; none on one whose cameras sit on the
        torso, which only bending the trunk would aim, the trunk the reach needs (G1: a
        ground ball unreachable with it, reached in 13 iterations without)."""
        if not self.robot.description.groups.get("head"):
            return []
        return [[GazeTask(self.robot, target=target)]]

    def _out_of_range(
        self,
        target: np.ndarray,
        hand: str,
        stance: np.ndarray,
        obstacles: tuple[Obstacle, ...],
        feet: dict[str, np.ndarray],
    ) -> str:
        """One line when the goal is out of range for sure, else ``""`` (`out_of_range`)."""
        return out_of_range(
            target,
            hand=hand,
            reach_height=self.reach_height[hand],
            max_walk_distance=self.max_walk_distance,
            stance=stance,
            obstacles=obstacles,
            feet=feet,
            sole=self.sole,
        )

    # -- iterations ------------------------------------------------------------------------------
    def _iterate(
        self,
        run: Hierarchy,
        q: np.ndarray,
        links: np.ndarray,
        q0: np.ndarray,
        t0: float,
        done: int,
        deadline: float = np.inf,
        keep_stuck: bool = False,
    ) -> Plan:
        """Algorithm 1 from ``(q, links)``; ``done`` iterations were spent before this run;
        stops at ``deadline`` (`resume`); ``keep_stuck``: a fixed point that misses only the
        obstacle clearance is returned, ``status == "stuck"`` (`resume`)."""
        aug = run.aug
        p = _Progress(removed_at=done)
        stuck = False
        for iteration in range(done + 1, done + self.max_iterations + 1):
            state = aug.state(q, links)
            run.history.append(state.footsteps.copy())
            values = run.values(state)
            e = run.error(state)
            if time.perf_counter() > deadline:
                return self._late(run, p, q0, iteration - 1, t0)
            late = deadline < np.inf and iteration > done + 1
            if late and not run.violations(values, sole_slack=self.tolerances.safe_sole_slack):
                p.safe = (q, links)
            if not run.unmet(state, values):
                p.best = (q, links)
                if p.removals < MAX_REMOVALS and removable(state, self.step_limits, run.locked):
                    p.removals, p.removed_at = p.removals + 1, iteration
                    links, p.e_previous = links[:-3], np.inf
                    continue
                return run.plan(state, iteration, t0, values)
            stalled = e > (1.0 - self.stall_ratio) * p.e_previous and e > self.hand_tolerance
            if p.best is not None:  # trying one step less: back to the last plan if it fails
                if stalled or iteration - p.removed_at > REMOVAL_ITERATIONS:
                    return run.plan(aug.state(*p.best), iteration, t0)
            elif stalled:
                no_gain = bool(p.insertions) and e > p.insertions[-1] - INSERTION_GAIN
                p.useless = p.useless + 1 if no_gain else 0
                k = state.n_links
                if p.useless >= USELESS_INSERTIONS or k >= self.max_steps:
                    why = "adding steps stopped helping" if p.useless else "the most steps allowed"
                    return run.unreachable(
                        f"{why}: {run.miss(state)} with {k} steps",
                        q0,
                        iteration,
                        t0,
                    )
                p.insertions.append(e)
                links = self.starts.clip(aug.chain, aug.chain.step_in_place(links))
                p.e_previous = np.inf
                continue
            try:
                dx = self._step(run, state, values)
            except HqpError as err:
                return run.unreachable(f"the QP solver failed: {err}", q0, iteration, t0)
            stuck = float(np.max(np.abs(dx), initial=0.0)) < FIXED_POINT_STEP
            if stuck:  # every later iteration would repeat this one
                break
            q, links = aug.integrate(q, links, dx)
            q, links = self.robot.clip_to_limits(q), self.starts.clip(aug.chain, links)
            p.e_previous = e
        if stuck and deadline < np.inf:
            return self._late(run, p, q0, iteration, t0)
        if p.best is not None:
            return run.plan(aug.state(*p.best), iteration, t0)
        state = aug.state(q, links)
        values = run.values(state)
        why = (
            f"stuck at a fixed point after {iteration - done} iterations"
            if stuck
            else f"no convergence within {self.max_iterations} iterations"
        )
        why = f"{why} ({'; '.join(run.unmet(state, values))})"
        if stuck and keep_stuck and not run.unmet(state, values, besides=True):
            return replace(run.plan(state, iteration, t0, values), status="stuck", reason=why)
        return run.unreachable(why, q0, iteration, t0)

    def _step(self, run: Hierarchy, state: AugmentedState, values: Values) -> np.ndarray:
        """Augmented step: the HQP of the hierarchy at ``state`` (`Hierarchy.qp`)."""
        qp = run.qp(state, values, self.trust_region)
        try:
            return np.asarray(qp.solve(self.backend).x)
        except HqpError:
            if self.fallback_backend is None:
                raise
            return np.asarray(qp.solve(self.fallback_backend).x)

    # -- results ---------------------------------------------------------------------------------
    def _late(
        self, run: Hierarchy, p: _Progress, q0: np.ndarray, iterations: int, t0: float
    ) -> Plan:
        """The plan at the deadline: the last reached point, else the last iterate past the
        start that violated no constraint (``status == "timeout"``), else unreachable."""
        if p.best is not None:
            return run.plan(run.aug.state(*p.best), iterations, t0)
        if p.safe is None:
            why = f"out of time after {iterations} iterations, with no iterate within constraints"
            return run.unreachable(why, q0, iterations, t0)
        state = run.aug.state(*p.safe)
        e = run.hand.position_error(state)
        why = f"out of time after {iterations} iterations, the palm {e * 1000:.1f} mm away"
        return replace(run.plan(state, iterations, t0), status="timeout", reason=why)

    def __repr__(self) -> str:
        return (
            f"FootstepPlanner({self.robot!r}, hand_tolerance={self.hand_tolerance} m, "
            f"com_margin={self.com.minimum} m, max_iterations={self.max_iterations}, "
            f"initial_guess={self.starts.initial_guess!r})"
        )
