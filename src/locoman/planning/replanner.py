"""Replanning while walking (the paper's Algorithm 2) from a warm plan state.

The state is a converged `Plan`: its chain (the two current feet, the links) and its final
posture. `Replanner.on_step_landed` re-roots the chain at the foot that just landed, at its
measured pose: the landed footprint becomes footprint 0, the links before it drop, and the rest
of the plan (footprints and final posture) moves rigidly with the drift. `Replanner.set_target`
moves the hand and gaze targets; `Replanner.replan` re-converges from the previous solution with
one of `STRATEGIES`. A replan that fails or runs out of time leaves the current plan in place.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import cast

import numpy as np

from locoman.checks import validate_point
from locoman.errors import InvalidInput, UnknownChoice
from locoman.geometry import Footstep, Side
from locoman.planning.augmented import AugmentedRobot
from locoman.planning.chain import FootstepChain
from locoman.planning.frozen import FrozenPosture, FrozenSolver
from locoman.planning.plan import Plan
from locoman.planning.planner import FootstepPlanner
from locoman.planning.prune import without_pair
from locoman.tasks import Obstacle, ObstacleClearanceTask
from locoman.tasks.both_hands import palm_point

STRATEGIES = ("full", "frozen", "timeout", "stop-and-go")
STEP_PERIOD = 0.8  # [s], one stepping period: the `timeout` budget and the `stop-and-go` limit
HANDED = ("reached", "stuck")  # the plans a replanner starts from (a stuck one it handed over)


@dataclass(frozen=True)
class ReplanResult:
    """The outcome of one replan.

    Attributes:
        status: ``"reached"`` (the new plan reaches the target), ``"intermediate"`` (`timeout`:
            the budget ran out in a state where every constraint holds; it was handed over),
            ``"stuck"`` (a fixed point on the target short of obstacle rows no step can mend,
            no worse than the current plan on any row: handed over; `Replanner._no_worse`),
            or ``"failed"`` (the current plan was kept; ``reason`` says why).
        plan: the current plan after the replan (the previous one when ``status == "failed"``).
        reason: one line when failed, intermediate or stuck, else ``""``.
        late: `stop-and-go` only: the replan took longer than a stepping period, so the
            pattern generator should step in place until the plan is ready.
        ms: wall time of the replan [ms].
        iterations: iterations done.
        strategy: the strategy used.
        searched: whether it tried plans with fewer steps (`Replanner.removable`), which
            takes several times a re-convergence's time.
    """

    status: str
    plan: Plan
    reason: str
    late: bool
    ms: float
    iterations: int
    strategy: str
    searched: bool = False

    @property
    def accepted(self) -> bool:
        """True when the replan replaced the current plan."""
        return self.status != "failed"


class Replanner:
    """Keeps a plan up to date while the robot walks and the target moves.

    Args:
        planner: the planner that made ``plan`` (its tasks and tolerances are reused).
        plan: a reached plan (or a stuck one a replanner handed over): the warm state.
        strategy: one of `STRATEGIES`.
        obstacles: the ground obstacles (default: the plan's).
        locked: the first ``locked`` planned footprints do not move (the swing foot is on its
            way there); `on_step_landed` locks the next one.
    """

    def __init__(
        self,
        planner: FootstepPlanner,
        plan: Plan,
        *,
        strategy: str = "full",
        obstacles: Sequence[Obstacle] | None = None,
        locked: int = 0,
    ):
        if strategy not in STRATEGIES:
            raise UnknownChoice("replanning strategy", strategy, STRATEGIES)
        if plan.status not in HANDED:
            raise InvalidInput(f"a replanner starts from a reached plan, got {plan.status!r}")
        if not (isinstance(locked, int) and 0 <= locked <= plan.steps):
            raise InvalidInput(f"locked must be an integer in [0, {plan.steps}], got {locked!r}")
        self.planner = planner
        self.strategy = strategy
        self.clearance = self._clearance(plan.obstacles if obstacles is None else obstacles)
        self.frozen = FrozenSolver(
            planner.robot,
            planner.step_limits,
            planner.separation,
            hand_tolerance=planner.hand_tolerance,
            max_steps=planner.max_steps,
        )
        self.target = plan.target.copy()
        self.locked = locked
        self.plan: Plan = plan
        self.chain: FootstepChain
        self.links: np.ndarray
        self.q: np.ndarray
        self.posture: FrozenPosture
        self._adopt(plan)

    # -- events ------------------------------------------------------------------------------
    def set_target(
        self, target: Sequence[float] | np.ndarray, *, obstacles: Sequence[Obstacle] | None = None
    ) -> None:
        """Move the hand and gaze targets to ``target`` (3,) [m], and the ground obstacles to
        ``obstacles`` when given (those that move with the target); takes effect at `replan`."""
        self.target = validate_point(target, "target")
        if obstacles is not None:
            self.clearance = self._clearance(obstacles)

    def _clearance(self, obstacles: Sequence[Obstacle]) -> ObstacleClearanceTask:
        """The planner's footprint clearance task from ``obstacles``."""
        return ObstacleClearanceTask(
            self.planner.sole, obstacles=obstacles, margin=self.planner.obstacle_margin
        )

    def on_step_landed(self, side: str, measured_pose: Sequence[float] | np.ndarray) -> None:
        """Re-root the chain at planned footprint 1, which the ``side`` foot just landed on,
        at its ``measured_pose`` (x, y, yaw) [m, m, rad]: the rest of the plan moves rigidly
        with the drift, and the next planned footprint is locked."""
        fs = self.plan.footsteps
        if len(fs) < 3:
            raise InvalidInput("no planned step left to land")
        if side != fs[2].side:
            raise InvalidInput(f"the next planned step is a {fs[2].side} step, not {side}")
        measured = np.asarray(measured_pose, dtype=float)
        if measured.shape != (3,) or not np.all(np.isfinite(measured)):
            raise InvalidInput(f"measured_pose must be 3 finite numbers, got {measured_pose!r}")
        poses = _poses(fs)
        self.chain = FootstepChain(support=measured, other=poses[1], support_side=side)
        self.links = self.links[3:]
        moved = self.chain.footsteps(self.links)
        anchor = moved[-1]
        q = self.posture.configuration(anchor)
        hand = self.posture.point(self.posture.hand, anchor)
        self.plan = replace(
            self.plan,
            footsteps=_footsteps(self.chain, moved),
            final_q=q,
            hand_error=float(np.linalg.norm(hand - self.plan.target)),
            com=self.posture.point(self.posture.com, anchor),
            history=[],
        )
        self.q = q
        self.locked = min(1, self.links.size // 3)

    @property
    def adjustable(self) -> bool:
        """Whether a replan can change the plan without adding steps: the posture is free
        (every strategy but ``frozen``), or a link is (``frozen``: neither the locked links nor
        the last, which its frozen final stance fixes)."""
        return self.strategy != "frozen" or self.links.size // 3 - self.locked > 1

    # -- replanning --------------------------------------------------------------------------
    def replan(
        self, *, budget_ms: float | None = None, grow: bool = True, fewer: bool = True
    ) -> ReplanResult:
        """Re-converge from the current plan toward the current target.

        Args:
            budget_ms: wall-time budget [ms]; default a stepping period for `timeout`, none
                for the others. A replan out of time is a failure, except for `timeout`, which
                hands over an intermediate state when every constraint holds there.
            grow: False: a ``frozen`` replan fails rather than add steps (the other
                strategies ignore it).
            fewer: False: a reached plan does not then try fewer steps (`_fewer_steps`).
        """
        t0 = time.perf_counter()
        if budget_ms is None:
            budget_ms = STEP_PERIOD * 1000 if self.strategy == "timeout" else np.inf
        deadline = t0 + budget_ms / 1000
        candidate = self._solve(self.links, deadline, grow=grow)
        handed = self.strategy == "timeout" and candidate.status == "timeout"
        stuck = candidate.status == "stuck" and self._no_worse(candidate)
        accepted = candidate.reached or stuck or (handed and candidate.iterations > 0)
        # a frozen solve that added steps stalled with fewer: fewer are not tried again
        grown = self.strategy == "frozen" and candidate.steps > self.plan.steps
        searched = False
        if accepted:
            self._adopt(candidate, full=self.strategy != "frozen")
            if candidate.reached and not grown and fewer:
                searched = self._fewer_steps(deadline)
        ms = (time.perf_counter() - t0) * 1000
        late = self.strategy == "stop-and-go" and ms > STEP_PERIOD * 1000
        if not accepted:
            reason = candidate.reason or "out of time"
            return ReplanResult(
                "failed", self.plan, reason, late, ms, candidate.iterations, self.strategy
            )
        self.plan = replace(self.plan, timing_ms=ms)
        status = "reached" if candidate.reached else "stuck" if stuck else "intermediate"
        iterations = candidate.iterations
        return ReplanResult(
            status, self.plan, candidate.reason, late, ms, iterations, self.strategy, searched
        )

    def _solve(self, links: np.ndarray, deadline: float, *, grow: bool = True) -> Plan:
        """The strategy's re-convergence from the current posture and ``links``; ``grow``
        False: a frozen solve fails rather than add steps."""
        return (
            self._frozen(links, deadline, grow=grow)
            if self.strategy == "frozen"
            else self._full(links, deadline)
        )

    def _full(self, links: np.ndarray, deadline: float) -> Plan:
        """Algorithm 1 on every DoF, warm-started from the current posture and ``links``."""
        return self.planner.resume(
            self.q,
            links,
            self.chain,
            self.target,
            hand=self.plan.hand,
            obstacles=self.clearance.obstacles,
            orientation=self.plan.orientation,
            locked=self.locked,
            deadline=deadline,
            grasp_stance=self.plan.grasp_stance,
        )

    def _frozen(self, links: np.ndarray, deadline: float, *, grow: bool = True) -> Plan:
        """The chain alone under the frozen posture (no Pinocchio call), from ``links``."""
        result = self.frozen.solve(
            self.posture,
            self.chain,
            links,
            self.target,
            self.clearance,
            locked=self.locked,
            deadline=deadline,
            grow=grow,
        )
        footsteps = result.footsteps
        anchor = footsteps[-1]
        hand = self.posture.point(self.posture.hand, anchor)
        miss = hand - self.target
        return replace(
            self.plan,
            status="reached" if result.converged else "unreachable",
            reason=result.reason,
            target=self.target.copy(),
            footsteps=_footsteps(self.chain, footsteps),
            final_q=self.posture.configuration(anchor),
            hand_error=math.sqrt(float(miss.dot(miss))),  # np.linalg.norm's own sum
            com=self.posture.point(self.posture.com, anchor),
            iterations=result.iterations,
            history=[],
        )

    def _no_worse(self, candidate: Plan) -> bool:
        """Whether ``candidate``, stuck short of the obstacle clearance (rows no step within
        the limits can mend: a locked stance inside the body clearance), meets every row the
        current plan meets and is no further below the margin on any other (same steps):
        handed over, it is nearer the rows than the plan the walk would keep (refused, the
        walk stayed on a plan moved rigidly with the drift; docs/reliability.md, class 62)."""
        task = self.clearance.locking(self.locked)
        aug = AugmentedRobot(self.planner.robot, self.chain)
        now = task.evaluate(aug.chain_state(self.links))[0]
        links = self.chain.links_from_footsteps(_poses(candidate.footsteps)[2:])
        new = task.evaluate(aug.chain_state(links))[0]
        slack = self.planner.tolerances.constraint
        return new.shape == now.shape and bool(np.all(new >= np.minimum(now, task.minimum) - slack))

    def removable(self, locked: int) -> bool:
        """Whether the plan would try fewer steps with its first ``locked`` footprints fixed:
        it has more than two steps above the fewest its final stance needs, and a pair of
        them is free (`without_pair`)."""
        limits = self.planner.step_limits
        return bool(without_pair(self.chain, self.links, limits, locked=locked))

    def _fewer_steps(self, deadline: float) -> bool:
        """While the plan has more than two steps above the fewest its final stance needs,
        try it without a pair of footprints (`without_pair`), re-converged; keep the first
        that reaches. ``frozen``, the real-time strategy, re-converges without adding steps
        back and stops at its first failed removal (the next replan tries again). Returns
        whether it tried any."""
        limits = self.planner.step_limits
        tried = False
        while True:
            for links in without_pair(self.chain, self.links, limits, locked=self.locked):
                tried = True
                candidate = self._solve(links, deadline, grow=False)
                if candidate.reached and candidate.steps < self.plan.steps:
                    self._adopt(candidate, full=self.strategy != "frozen")
                    break
                if self.strategy == "frozen":
                    return tried
            else:
                return tried

    def _adopt(self, plan: Plan, *, full: bool = True) -> None:
        """Make ``plan`` the current plan: its chain, links and (unless the posture stayed
        frozen, ``full`` False) its posture."""
        self.plan = plan
        poses = _poses(plan.footsteps)
        fs = plan.footsteps
        if full:
            self.chain = FootstepChain(support=poses[1], other=poses[0], support_side=fs[1].side)
        self.links = self.chain.links_from_footsteps(poses[2:])
        self.q = plan.final_q
        if full:
            robot = self.planner.robot
            robot.forward(plan.final_q)
            palm = palm_point(robot, robot.data, plan.hand)
            self.posture = FrozenPosture.of(plan.final_q, poses, palm, plan.com)

    def __repr__(self) -> str:
        return (
            f"Replanner(strategy={self.strategy!r}, {self.plan.steps} steps, "
            f"target={np.round(self.target, 3).tolist()}, locked={self.locked})"
        )


def _poses(footsteps: Sequence[Footstep]) -> np.ndarray:
    """(n, 3) poses (x, y, yaw) of footsteps."""
    return np.array([(f.x, f.y, f.yaw) for f in footsteps])


def _footsteps(chain: FootstepChain, poses: np.ndarray) -> list[Footstep]:
    """Footsteps of a plan from the chain's poses (rows in plan order)."""
    sides = chain.sides(len(poses) - 2)
    rows = zip(sides, poses.tolist(), strict=True)
    return [Footstep(cast(Side, s), x, y, yaw) for s, (x, y, yaw) in rows]
