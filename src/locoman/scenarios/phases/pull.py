"""The pull phase: the hand holds a door's handle, the robot walks backwards and the hand follows
the handle's arc about the hinge until the leaf is open.

1. Stand up: from the reach's final posture, the CoM goes back over the midpoint of the feet at
   the walking height and the waist upright (`ReachTransfer`), the hand holding the handle
   where it is; the angular momentum regulation of the walk blends back in. From then on the
   holding arm's joints keep `ARM_MARGIN` inside their limits (docs/reliability.md class 75).
2. Segments: the next arc point is the handle with the leaf ``segment`` further open (the
   angle measured in the simulated world). The stance keeps the offset from the handle it had
   at the grasp, at the same heading (`stance_steps`: short regular steps to it, the feet's
   spacing brought inside the step limits and each step within them from the foot it is
   taken from, whatever stance a landing drift left). The pattern generator walks the steps,
   the hand target slides along the arc with the walk's progress (the CoM reference's share of
   the way to the new stance), held back while a foot on the ground would be on the leaf
   further on (`walk_opening`: a staggered grasp stance's front foot first steps away), and
   the palm turns about z with the leaf. Each walk keeps the upper body's posture as it
   stands at its start, as `WalkPhase` does (the reach's final posture, 1.3 rad from the
   body standing up with the handle held, kept the posture level at the loop-gain bound,
   whose steps jumped the rates: docs/reliability.md class 82). Feet that hold the leaf
   short of the segment's end move its stance back along the heading (at most
   `BACK_OFF_MAX`); the phase fails when they hold it at its start. The robot then stands
   until the CoM reference is at rest and the hand on its target, so the next segment starts
   from standing. (`FootstepPlanner` reaches every arc point from the grasp stance without a
   step, twisting the torso: its footsteps cannot follow the door; ``docs/scenarios/door.md``.)
3. Stop once the world's hinge angle is within a degree of ``goal``, at a fall, at a
   footprint on the leaf, or after ``max_segments``.

The phase runs on the run's `ControlLoop` (its stabilizer restarted: the reach released it),
one period per `PullPhase.tick`. The hand target is the controller's palm at the grasp carried
with the leaf to the planned angle (`PullPhase.hold`; not the handle's end, which the welded
palm may be off: docs/reliability.md class 51): in MuJoCo the grasp weld pulls the leaf, in
the kinematic simulator the leaf follows the palm (`KinematicDoor`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Generator
from dataclasses import replace
from typing import cast

import numpy as np

from locoman.control.controller import walking_waist
from locoman.control.reach_transfer import ReachTransfer
from locoman.geometry import Side, rot2, stance_midpoint, yaw_rotation
from locoman.planning import Footstep
from locoman.robots import SIDES, StepLimits
from locoman.scenarios.loop import AfterGrasp, Reference
from locoman.scenarios.phases.leaf_clearance import SWEEP_STEP, Opening, walk_opening
from locoman.scenarios.result import Replan, ReplanEvent
from locoman.scenarios.verdict import Verdict
from locoman.tasks import Obstacle
from locoman.tasks.limited_steps import spacing_within_step_limits, steps_within_step_limits
from locoman.walking import PatternGenerator, walk_footsteps

MAX_STEP = (0.10, 0.05)
"""[m] largest step of the pull along and across the heading (short: the hand stays on the
handle while the body moves)."""
SPACING_MARGIN = 0.01
"""[m] the pull's feet spacing is kept this far inside the step limits' ``dy`` range."""
BACK_OFF = 0.01
"""[m] a segment's stance on the leaf moves back along the heading by this much at a time ..."""
BACK_OFF_MAX = 0.05
"""... up to this [m] (the hand holds on to the handle: the arm takes up the difference)."""
SETTLE = 0.5
"""[s] the robot stands at least this long after each segment before the angle is measured ..."""
SETTLE_ERROR = 0.005
"""... until the hand's error is below this [m] ..."""
REST_SPEED = 1e-4
"""... and the CoM reference slower than this [m/s] (the next walk starts from rest: a
velocity step of the reference is a spike of the ZMP) ..."""
SETTLE_MAX = 3.0
"""... or for this long at most [s]."""
ARM_MARGIN = 0.1
"""[rad] the holding arm's joints keep this far inside their limits through the pull (the
controller's joint limits, `WholeBodyController.keep_off_limits`): the stand-up had put
`R_SHOULDER_R` on its limit with the palm welded (docs/reliability.md class 75)."""


class PullPhase:
    """Pull the held door ``door`` open to ``goal`` [rad] walking backwards (see the module).

    Args:
        start: the run at the grasp (`AfterGrasp`).
        hand: the hand that holds the handle.
        door: the door's name in the simulator (its state's ``angle`` is the hinge's).
        handle: (3,) world position of the held point of the handle at a hinge angle [rad] [m].
        hinge: (2,) world position of the hinge's axis [m].
        obstacles: the ground obstacles the footprints keep off with the leaf at a hinge angle
            [rad].
        goal: hinge angle to open to [rad]; segment: the leaf's turn per segment [rad].
        max_step: largest step along and across the heading [m] (`stance_steps`).
        max_segments: at most this many segments.

    The pull's steps keep the run's step margin inside the step limits, as the walk's do
    (`AfterGrasp.step_margin`): a step clipped onto the limits' edge left them by the soles'
    tracking error (3 of 30 door runs of a kinematic sweep, session 8).

    Its verdict: "" unless it fell or a footprint would land on the leaf (the scenario judges
    the final angle); each segment is recorded as a `Replan` (`ControlLoop.record`).
    """

    def __init__(
        self,
        start: AfterGrasp,
        *,
        hand: str,
        door: str,
        handle: Callable[[float], np.ndarray],
        hinge: np.ndarray,
        obstacles: Callable[[float], list[Obstacle]],
        goal: float,
        segment: float,
        max_step: tuple[float, float] = MAX_STEP,
        max_segments: int = 8,
    ):
        self.loop = loop = start.loop
        self.door = door
        self.handle = handle
        self.obstacles = obstacles
        self.goal = goal
        self.segment = segment
        self.max_step = max_step
        self.max_segments = max_segments
        robot = loop.simulator.robot
        self.step_limits = robot.description.step_limits.shrunk(*start.step_margin)
        self.palm_rotation = robot.frame_placement(robot.palm_frame(hand), loop.q_ref).rotation
        self.palm_point = loop.recorder.palm(loop.q_ref, hand)  # the controller's, at the grasp
        self.hinge = np.asarray(hinge, dtype=float)
        self.hand_error = math.inf
        self.hand = cast(Side, hand)
        self.arm = robot.description.groups[f"{hand}_arm"]
        self._script = self._pull(start.held)

    def tick(self, t: float) -> Verdict | None:
        """One period of the pull at the loop's time ``t`` [s]; at the verdict, the
        controller's arm back to its limits."""
        del t
        try:
            next(self._script)
        except StopIteration as stop:
            self.loop.controller.keep_off_limits((), None)
            return cast(Verdict, stop.value)
        return None

    def angle(self) -> float:
        """The door's hinge angle in the simulated world [rad]."""
        return float(self.loop.simulator.object_state(self.door).angle or 0.0)

    def hold(self, turn: float) -> None:
        """Aim the palm where it was at the grasp, carried with the leaf turned by ``turn``
        [rad] since (about the hinge's axis): position and orientation (the grasp's weld holds
        the palm to the leaf)."""
        R = yaw_rotation(turn) @ self.palm_rotation
        point = self.palm_point.copy()
        point[:2] = self.hinge + rot2(turn) @ (self.palm_point[:2] - self.hinge)
        self.loop.controller.set_hand_target(point, orientation=R)

    def _track(self, reference: Reference) -> Verdict | None:
        """One period of ``reference`` (its sample at the loop's time); a fall's verdict."""
        loop = self.loop
        sample = replace(reference.sample, t=loop.t)
        tick = loop.tick(replace(reference, sample=sample))
        self.hand_error = tick.output.errors["hand"]
        return tick.verdict

    def _feet(self) -> dict[str, Footstep]:
        """The soles' poses in the controller's configuration."""
        return {side: self.loop.recorder.sole_pose(self.loop.q_ref, side) for side in SIDES}

    def _generator(
        self, feet: dict[str, Footstep], steps: tuple[Footstep, ...]
    ) -> PatternGenerator:
        """The pattern generator of a segment's ``steps`` from ``feet``."""
        settings = self.loop.settings
        return PatternGenerator(
            feet["left"],
            feet["right"],
            zc=settings.zc,
            steps=steps,
            timing=settings.timing,
            dt=self.loop.dt,
        )

    def _segment(
        self, feet: dict[str, Footstep], goal: np.ndarray, start: float, aim: float
    ) -> tuple[tuple[Footstep, ...], Opening]:
        """The segment's steps from ``feet`` to the stance at ``goal`` (2,) [m] (`stance_steps`)
        and the leaf's angle along their walk (`walk_opening`); while the feet would hold the leaf
        short of ``aim`` [rad], the stance moves back along the heading, `BACK_OFF` at a time
        up to `BACK_OFF_MAX` (the one that opens farthest is kept)."""
        yaw = stance_midpoint(feet["left"].pose, feet["right"].pose)[2]
        back = -np.array([math.cos(yaw), math.sin(yaw)])
        best: tuple[tuple[Footstep, ...], Opening] | None = None
        for k in range(round(BACK_OFF_MAX / BACK_OFF) + 1):
            aim_at = goal + k * BACK_OFF * back
            steps = stance_steps(feet, aim_at, self.max_step, self.step_limits, first=self.hand)
            sole = self.loop.simulator.robot.description.sole
            generator = self._generator(feet, steps)
            opening = walk_opening(generator, steps, (start, aim), self.obstacles, sole)
            if best is None or (opening.clear, opening.reached) > (best[1].clear, best[1].reached):
                best = steps, opening
            if opening.clear and opening.reached >= aim:
                break
        assert best is not None
        return best

    def _pull(self, held: Reference) -> Generator[None, None, Verdict]:
        """The pull, one yield per control period; returns its verdict."""
        loop, settings, handle = self.loop, self.loop.settings, self.handle
        dt = loop.dt
        loop.restart_stabilizer()  # the reach released it; the pull walks again
        # 1. stand up, holding the handle where it is
        end = held.sample
        middle = np.mean([f.position for f in (end.left, end.right)], axis=0)
        yaw = float(np.mean([f.yaw for f in (end.left, end.right)]))
        waist = held.waist if held.waist is not None else walking_waist(end)
        up = ReachTransfer(
            replace(end, t=0.0),
            waist_start=waist[0],
            com=np.array([middle[0], middle[1], settings.zc]),
            waist=yaw_rotation(yaw),
            duration=settings.reach_duration,
        )
        loop.controller.regulate_momentum(True)
        loop.controller.keep_off_limits(self.arm, ARM_MARGIN, loop.q_ref)
        standing = list(self._feet().values())
        grasped_at = self.angle()
        self.hold(0.0)
        for k in range(round(up.duration / dt)):
            reference = Reference(up.sample(k * dt), up.waist(k * dt), standing)
            if (verdict := self._track(reference)) is not None:
                return verdict
            yield
        # 2. segments: the stance keeps the offset from the handle it had at the grasp
        feet = self._feet()
        offset = stance_midpoint(feet["left"].pose, feet["right"].pose)[:2]
        offset = offset - handle(self.angle())[:2]
        for _ in range(self.max_segments):
            start = self.angle()
            if start >= self.goal - math.radians(1.0):
                break
            aim = min(start + self.segment, self.goal)
            t0 = loop.t
            feet_now = self._feet()
            goal = handle(aim)[:2] + offset
            steps, opening = self._segment(feet_now, goal, start, aim)
            hit = not opening.clear or opening.reached < start + SWEEP_STEP
            record = Replan(
                t0,
                0.0,
                "door turned",
                accepted=not hit,
                steps=len(steps),
                applied_at=None if hit else t0,
                detail="a footprint overlaps the leaf" if hit else "",
            )
            loop.record(ReplanEvent(record))
            if hit:
                return Verdict(
                    f"the steps to pull the door from {math.degrees(start):.1f} to "
                    f"{math.degrees(aim):.1f} deg put a foot on the leaf"
                )
            generator = self._generator(feet_now, steps)
            loop.controller.set_posture(loop.q_ref)  # walk with the upper body as it stands
            angles = opening.angles
            i = 0
            while not generator.finished:
                now = float(angles[min(i, angles.size - 1)])
                self.hold(now - grasped_at)
                reference = Reference(generator.sample(), None, generator.footprints, generator)
                if (verdict := self._track(reference)) is not None:
                    return verdict
                i += 1
                yield
            aim = opening.reached
            self.hold(aim - grasped_at)
            for k in range(round(SETTLE_MAX / dt)):  # the CoM comes to rest
                sample = generator.sample()
                reference = Reference(sample, None, generator.footprints, generator)
                if (verdict := self._track(reference)) is not None:
                    return verdict
                yield
                still = float(np.linalg.norm(sample.com_velocity)) < REST_SPEED
                if k * dt >= SETTLE and still and self.hand_error < SETTLE_ERROR:
                    break
        return Verdict("")


def stance_steps(
    feet: dict[str, Footstep],
    goal: np.ndarray,
    max_step: tuple[float, float],
    limits: StepLimits,
    *,
    first: Side | None = None,
) -> tuple[Footstep, ...]:
    """The steps that move the stance of ``feet`` (its midpoint) to ``goal`` (2,) [m] at the
    same heading, each at most ``max_step`` (along, across the heading) [m]: a regular walk
    (`walk_footsteps`), the feet side by side at the end, their spacing across the heading
    as they stand but brought `SPACING_MARGIN` inside the ``limits``' ``dy`` range (a landing
    drift may have put it outside), about the same midpoints. Each step is then moved into the
    step ``limits`` from the foot it is taken from (`steps_within_step_limits`: the first step from
    a stance foot turned off the heading). ``first``: the foot that steps first (None:
    `walk_footsteps`' default); the pull's is the holding hand's: with the support under
    that hand the weight shift carried the pelvis toward the held palm, folded the waist
    onto its limits and the first single support fell (docs/reliability.md class 80)."""
    left, right = feet["left"], feet["right"]
    x, y, yaw = stance_midpoint(left.pose, right.pose)
    dx, dy = rot2(yaw).T @ (np.asarray(goal, dtype=float) - [x, y])
    n = max(2, math.ceil(abs(dx) / max_step[0]), math.ceil(abs(dy) / max_step[1]))
    spacing = float((rot2(yaw).T @ [left.x - right.x, left.y - right.y])[1])
    half = spacing_within_step_limits(spacing, limits, margin=SPACING_MARGIN) / 2.0
    walk = walk_footsteps(left, right, n, dx=dx / n, dy=dy / n, first=first, half_width=half)
    return steps_within_step_limits(feet, walk, limits)
