"""The hierarchy the planner solves at each iteration: its task levels, highest priority first,
the per-iteration step bounds (`TrustRegion`), and the tolerances that judge a plan.

Levels (the paper's list, docs/planning.md): bounds (joint and step limits, locked links), CoM
in the final support polygon, self-collision, footprint separation and obstacle clearance, the
soles on the final footprints, the hand, the gaze, posture and nominal step. The motion of the
final stance is bounded by a row level of its own, first (the links add up along the chain).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace
from functools import lru_cache
from typing import NamedTuple

import numpy as np

from locoman.geometry import Footstep
from locoman.hqp import HqpSolution, Level, solve_rows
from locoman.hqp.level import stacked_levels
from locoman.planning.augmented import AugmentedRobot
from locoman.planning.plan import Plan, RobotFrames
from locoman.tasks import (
    AugmentedState,
    BoundTask,
    ComPolygonTask,
    HandTask,
    MinimumTask,
    ObstacleClearanceTask,
    SoleTask,
    Task,
)
from locoman.tasks.both_hands import BothHandsTask
from locoman.tasks.grasp_stance import GraspStanceTask

GAINS = {"hand": (1.0, 0.15), "gaze": (1.0, 0.3), "posture": (0.3, 0.5), "nominal_step": (0.3, 0.2)}
"""Gain and largest norm of an equality task's target change per iteration, by task name
(others: gain 1, no limit)."""
POLISH_BELOW = 10.0  # hand errors under this many tolerances drop gaze and posture levels

Values = dict[Task, tuple[np.ndarray, np.ndarray]]
"""Each row task's (value, Jacobian) at a state."""


class StepQp(NamedTuple):
    """The HQP of one iteration as one stacked system (`locoman.hqp.solve_rows`): rows
    ``lower <= A dx <= upper`` (m, n), level i the next ``sizes[i]`` rows named ``names[i]``,
    and the bounds ``lb <= dx <= ub`` (n,)."""

    A: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    sizes: list[int]
    names: list[str]
    lb: np.ndarray
    ub: np.ndarray

    def levels(self) -> list[Level]:
        """The levels, each a checked `Level`."""
        return stacked_levels(self.A, self.lower, self.upper, self.sizes, self.names)

    def solve(self, backend: str) -> HqpSolution:
        """The HQP's solution by ``backend`` (`locoman.hqp.solve_rows`)."""
        return solve_rows(*self, backend=backend)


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
        scale = min(max(hand_error / self.stance_shrink_below, self.stance_floor), 1.0)
        move, turn = scale * self.stance_translation, scale * self.stance_rotation
        return np.array([move, move, turn, move, move, turn])


@dataclass(frozen=True)
class Tolerances:
    """What a reached plan may leave unmet.

    Attributes:
        hand: distance of the palm point to the target [m].
        sole_position, sole_rotation: a sole off its footprint [m], [rad].
        orientation: the palm's orientation error, when one is asked [rad].
        constraint: slack of the inequality constraints [m].
        safe_sole_slack: an intermediate state handed over at a deadline keeps its soles
            within this many sole tolerances (1 mm).
    """

    hand: float = 0.001
    sole_position: float = 1e-4
    sole_rotation: float = 1e-3
    orientation: float = 1e-2
    constraint: float = 1e-4
    safe_sole_slack: float = 10.0


@dataclass
class Hierarchy:
    """The levels of one planning run on the augmented robot, and the chain's history.

    Attributes:
        aug: the augmented robot (robot and footstep chain).
        hand: the manipulation task. obstacles: the footprints' obstacle clearance.
        soles: the two sole tasks (judged apart: a plan's soles are on their footprints).
        com: the CoM in the final support polygon (a plan reports its margin).
        levels: task lists, highest priority first; `BoundTask`s enter as variable bounds.
        tolerances: what a reached plan may leave unmet.
        frames: what a plan publishes about the robot (`RobotFrames.of` for the hand).
        locked: the first links, held fixed (footprints the feet are moving to).
        stance: the final stance's `GraspStanceTask` (in the footprints' level), if any.
        history: footstep poses (k+2, 3) at every iteration.
    """

    aug: AugmentedRobot
    hand: HandTask | BothHandsTask
    obstacles: ObstacleClearanceTask
    soles: list[SoleTask]
    com: ComPolygonTask
    levels: list[list[Task]]
    tolerances: Tolerances
    frames: RobotFrames
    locked: int = 0
    stance: GraspStanceTask | None = None
    history: list[np.ndarray] = field(default_factory=list)

    @property
    def row_tasks(self) -> list[Task]:
        """Every task that gives QP rows (not bounds)."""
        return [t for level in self.levels for t in level if not isinstance(t, BoundTask)]

    def error(self, state: AugmentedState) -> float:
        """What the iterations drive to zero [m]: the hand's position error, plus the final
        stance's shortfall from its grasp stance (the hand may reach first: steps are then
        added, and the stance's trust region kept open, until the stance allows the grasp)."""
        e = self.hand.position_error(state)
        return e if self.stance is None else e + self.stance.shortfall(state)

    def miss(self, state: AugmentedState) -> str:
        """What keeps ``state`` from its target, in words (an unreachable plan's reason)."""
        e = self.hand.position_error(state)
        words = f"the {self.hand.side} palm stays {e:.3f} m from the target"
        short = 0.0 if self.stance is None else self.stance.shortfall(state)
        return words + (f", the stance {short:.3f} short of its grasp stance" if short else "")

    def values(self, state: AugmentedState) -> Values:
        """Every row task's (value, Jacobian) at ``state``."""
        return {task: task.evaluate(state) for task in self.row_tasks}

    def qp(self, state: AugmentedState, values: Values, trust: TrustRegion) -> StepQp:
        """The HQP of one step at ``state``: levels of the linearized rows (the stance's trust
        row level first; gaze and posture dropped once the hand is near) and the bounds."""
        e = self.error(state)
        bound = _trust_vector(trust, state.nv, state.n_links)
        lb, ub = -bound, bound.copy()
        blocks, lowers, uppers, sizes, names = [], [], [], [], []
        if state.n_links:  # the links add up: bound the final stance's motion as rows
            stance = trust.stance(e)
            J = state.augment(np.zeros((6, state.nv)), state.footstep_jacobians[-2:].reshape(6, -1))
            blocks.append(J)
            lowers.append(-stance)
            uppers.append(stance)
            sizes.append(6)
            names.append("stance_trust")
        polish = e < POLISH_BELOW * self.tolerances.hand
        last = self.levels.index([self.hand]) + 1 if polish else None
        for tasks in self.levels[:last]:
            rows = 0
            for task in tasks:
                if isinstance(task, BoundTask):
                    idx, lo, hi = task.step_bounds(state)
                    lb[idx] = np.maximum(lb[idx], lo)
                    ub[idx] = np.minimum(ub[idx], hi)
                    continue
                f, J = values[task]
                lower, upper = task.step_sides(state, f)
                if lower.size and task.equality:
                    lower = upper = _scaled(lower, *GAINS.get(task.name, (1.0, np.inf)))
                if lower.size:
                    blocks.append(J)
                    lowers.append(lower)
                    uppers.append(upper)
                    rows += lower.size
            if rows:
                sizes.append(rows)
                names.append("+".join(t.name for t in tasks))
        A = np.concatenate(blocks) if blocks else np.zeros((0, state.n))
        lower = np.concatenate(lowers) if lowers else np.zeros(0)
        upper = np.concatenate(uppers) if uppers else np.zeros(0)
        return StepQp(A, lower, upper, sizes, names, lb, np.maximum(ub, lb))

    def plan(
        self, state: AugmentedState, iterations: int, t0: float, values: Values | None = None
    ) -> Plan:
        """The reached plan at ``state`` after ``iterations``, planning since ``t0``
        (`time.perf_counter` [s]); ``values`` (of ``state``, when known) give the CoM margin."""
        margin = (
            self.com.com_margin(state) if values is None else float(np.min(values[self.com][0]))
        )
        return Plan(
            status="reached",
            reason="",
            target=self.hand.target.copy(),
            hand=self.hand.side,
            orientation=self.hand.orientation,
            footsteps=[
                Footstep.at(side, pose)
                for side, pose in zip(state.sides, state.footsteps, strict=True)
            ],
            final_q=state.q.copy(),
            hand_error=self.hand.position_error(state),
            com_margin=margin,
            com=state.p_world_com.copy(),
            iterations=iterations,
            timing_ms=(time.perf_counter() - t0) * 1000,
            frames=self.frames,
            history=self.history,
            obstacles=self.obstacles.obstacles,
            grasp_stance=None if self.stance is None else self.stance.stance,
        )

    def unreachable(self, reason: str, q0: np.ndarray, iterations: int, t0: float) -> Plan:
        """The unreachable plan: the current feet and ``q0``, with its one-line ``reason``."""
        plan = self.plan(self.aug.state(q0, np.zeros(0)), iterations, t0)
        return replace(plan, status="unreachable", reason=reason)

    def unmet(self, state: AugmentedState, values: Values, *, besides: bool = False) -> list[str]:
        """What keeps the state from being a reached plan (empty when it is one); ``besides``:
        what else than the obstacle clearance."""
        unmet = []
        e = self.hand.position_error(state)
        if e > self.tolerances.hand:
            unmet.append(f"hand error {e * 1000:.1f} mm")
        if self.hand.orientation is not None:
            e_rot = float(np.linalg.norm(values[self.hand][0][3:]))
            if e_rot > self.tolerances.orientation:
                unmet.append(f"hand orientation error {e_rot:.3f} rad")
        return unmet + self.violations(values, besides=besides)

    def violations(
        self, values: Values, *, sole_slack: float = 1.0, besides: bool = False
    ) -> list[str]:
        """The constraints (soles on their footprints within ``sole_slack`` times their
        tolerances, inequalities; ``besides``: other than the obstacle clearance) that the
        state violates."""
        tol = self.tolerances
        unmet = []
        for sole in self.soles:
            err = values[sole][0]
            off = float(np.linalg.norm(err[:3]))
            turn = float(np.linalg.norm(err[3:]))
            if off > sole_slack * tol.sole_position or turn > sole_slack * tol.sole_rotation:
                unmet.append(f"{sole.side} sole off its footprint by {off * 1000:.2f} mm")
        for task in self.row_tasks:
            if isinstance(task, MinimumTask) and not (besides and task is self.obstacles):
                f = values[task][0]
                if f.size and f.min() < task.minimum - tol.constraint:
                    unmet.append(f"{task.what} {f.min():.4f} m < {task.minimum:.3f} m")
        return unmet


@lru_cache(maxsize=128)
def _trust_vector(trust: TrustRegion, nv: int, n_links: int) -> np.ndarray:
    """`TrustRegion.vector`, read-only and kept: it is the same at every iteration with as
    many links."""
    bound = trust.vector(nv, n_links)
    bound.flags.writeable = False
    return bound


def _scaled(target: np.ndarray, gain: float, limit: float) -> np.ndarray:
    """The target ``-e`` of equality rows ``A dx = -e`` as ``-gain e``, its norm clamped to
    ``limit`` (a bounded task step per iteration)."""
    target = gain * target
    norm = math.sqrt(target.dot(target))  # `np.linalg.norm` of a vector, without its overhead
    if norm > limit:
        target *= limit / norm
    return target
