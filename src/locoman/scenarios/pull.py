"""The pull phase: the hand holds a door's handle, the robot walks backwards and the hand follows
the handle's arc about the hinge until the leaf is open.

1. Stand up: from the reach's final posture, the CoM goes back over the midpoint of the feet at
   the walking height and the waist upright (`ReachTransfer`), the hand holding the handle
   where it is; the angular momentum regulation of the walk blends back in.
2. Segments: the next arc point is the handle with the leaf ``segment`` further open (the
   angle measured in the simulated world). The stance keeps the offset from the handle it had
   at the grasp, at the same heading (`stance_steps`: short regular steps to it); a footprint
   on the leaf at the segment's end fails the phase. The pattern generator walks the steps,
   the hand target slides along the arc with the walk's progress (the CoM reference's share of
   the way to the new stance) and the palm turns about z with the leaf. The robot then stands
   until the CoM reference is at rest and the hand on its target, so the next segment starts
   from standing. (`FootstepPlanner` reaches every arc point from the grasp stance without a
   step, twisting the torso: its footsteps cannot follow the door; ``docs/scenarios/door.md``.)
3. Stop once the world's hinge angle is within a degree of ``goal``, at a fall, at a
   footprint on the leaf, or after ``max_segments``.

The hand target is the handle's arc point at the planned angle: in MuJoCo the grasp weld pulls
the leaf, in the kinematic simulator the leaf follows the palm (`KinematicDoor`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import replace

import numpy as np

from locoman.control.reach_transfer import ReachTransfer
from locoman.control.walking_stabilizer import MeasuredRobot, WalkingStabilizer
from locoman.geometry import rot2, stance_midpoint, yaw_rotation
from locoman.planning import Footstep
from locoman.robots import SIDES
from locoman.scenarios.phase import AfterGrasp, PhaseOutcome
from locoman.scenarios.result import Replan
from locoman.tasks import Obstacle
from locoman.walking import PatternGenerator, WalkSample, walk_footsteps

MAX_STEP = (0.10, 0.05)
"""[m] largest step of the pull along and across the heading (short: the hand stays on the
handle while the body moves)."""
SETTLE = 0.5
"""[s] the robot stands at least this long after each segment before the angle is measured ..."""
SETTLE_ERROR = 0.005
"""... until the hand's error is below this [m] ..."""
REST_SPEED = 1e-4
"""... and the CoM reference slower than this [m/s] (the next walk starts from rest: a
velocity step of the reference is a spike of the ZMP) ..."""
SETTLE_MAX = 3.0
"""... or for this long at most [s]."""


class _Puller:
    """The control loop of the phase: one `tick` per control period."""

    def __init__(self, phase: AfterGrasp, hand: str):
        self.phase = phase
        self.hand = hand
        sim, settings = phase.simulator, phase.settings
        self.dt = sim.params.control_period
        self.q_ref = phase.q_ref
        self.t = phase.transfer.end_time  # the run's reference clock goes on
        self.measured: MeasuredRobot | None = None
        if settings.stabilize and isinstance(sim, MeasuredRobot):
            self.measured = sim
        self.stabilizer = WalkingStabilizer(sim.robot, zc=settings.zc, dt=self.dt)
        self.footsteps: list[Footstep] = []
        self.hand_error = math.inf
        robot = sim.robot
        self.palm_rotation = robot.frame_placement(robot.palm_frame(hand), self.q_ref).rotation

    def hold(self, point: np.ndarray, turn: float) -> None:
        """Aim the palm at ``point`` (3,) [m], turned by ``turn`` [rad] about z from its
        orientation at the grasp (the leaf's turn: the grasp holds the palm to it)."""
        R = yaw_rotation(turn) @ self.palm_rotation
        self.phase.controller.set_hand_target(point, orientation=R)

    def tick(
        self,
        sample: WalkSample,
        waist: tuple[np.ndarray, np.ndarray] | None,
        footprints: Sequence[Footstep],
    ) -> bool:
        """Track ``sample`` (its time is the segment's) one period, walking ``footprints``
        (for the run's observer); True at a fall."""
        p, ctl, sim = self.phase, self.phase.controller, self.phase.simulator
        sample = replace(sample, t=self.t)
        ref = sample if self.measured is None else self.stabilizer.correct(sample, self.measured)
        q = sim.q_measured()
        ctl.track(ref, waist=waist)
        out = ctl.step(self.q_ref)
        self.q_ref = out.q_des
        self.hand_error = out.errors["hand"]
        status = sim.step(self.q_ref, qd_des=out.v)
        if p.observer is not None:
            p.observer(footprints)
        p.recorder.add(
            q,
            sample,
            sim,
            hand_error=out.errors["hand"],
            posture_error=out.errors["posture"],
            hand_active=out.hand_active,
        )
        self.t += self.dt
        return status.fallen

    def landed(self, side: str) -> None:
        self.footsteps.append(
            self.phase.recorder.sole_pose(self.phase.simulator.q_measured(), side)
        )


def pull_open(
    phase: AfterGrasp,
    *,
    hand: str,
    door: str,
    handle: Callable[[float], np.ndarray],
    obstacles: Callable[[float], list[Obstacle]],
    goal: float,
    segment: float,
    max_step: tuple[float, float] = MAX_STEP,
    max_segments: int = 8,
) -> PhaseOutcome:
    """Pull the held door ``door`` open to ``goal`` [rad] walking backwards (see the module).

    Args:
        phase: the run's state at the grasp.
        hand: the hand that holds the handle.
        door: the door's name in the simulator (its state's ``angle`` is the hinge's).
        handle: (3,) world position of the held point of the handle at a hinge angle [rad] [m].
        obstacles: the ground obstacles the footprints keep off with the leaf at a hinge angle
            [rad].
        goal: hinge angle to open to [rad]; segment: the leaf's turn per segment [rad].
        max_step: largest step along and across the heading [m] (`stance_steps`).
        max_segments: at most this many segments.

    Returns:
        the footsteps, one `Replan` per segment and a reason ("" unless it fell or a footprint
        would land on the leaf); the scenario judges the final angle.
    """
    sim, settings, ctl = phase.simulator, phase.settings, phase.controller
    puller = _Puller(phase, hand)
    outcome = PhaseOutcome(reason="", footsteps=puller.footsteps)

    def angle() -> float:
        return float(sim.object_state(door).angle or 0.0)

    def fell() -> PhaseOutcome:
        status = sim.status
        outcome.reason = f"the robot fell at t = {status.fall_time:.2f} s: {status.fall_reason}"
        return outcome

    # 1. stand up, holding the handle where it is
    end = phase.transfer.sample(phase.transfer.end_time)
    feet = [end.left, end.right]
    middle = np.mean([f.position for f in feet], axis=0)
    yaw = float(np.mean([f.yaw for f in feet]))
    up = ReachTransfer(
        replace(end, t=0.0),
        waist_start=phase.transfer.waist(phase.transfer.end_time)[0],
        com=np.array([middle[0], middle[1], settings.zc]),
        waist=yaw_rotation(yaw),
        duration=settings.reach_duration,
    )
    ctl.regulate_momentum(True)
    standing = [phase.recorder.sole_pose(puller.q_ref, side) for side in SIDES]
    grasped_at = angle()
    puller.hold(handle(grasped_at), 0.0)
    for k in range(round(up.duration / puller.dt)):
        if puller.tick(up.sample(k * puller.dt), up.waist(k * puller.dt), standing):
            return fell()
    # 2. segments: the stance keeps the offset from the handle it had at the grasp
    feet_now = {side: phase.recorder.sole_pose(puller.q_ref, side) for side in SIDES}
    offset = (
        stance_midpoint(feet_now["left"].pose, feet_now["right"].pose)[:2] - handle(angle())[:2]
    )
    sole = sim.robot.description.sole
    for _ in range(max_segments):
        start = angle()
        if start >= goal - math.radians(1.0):
            break
        aim = min(start + segment, goal)
        t0 = puller.t
        feet_now = {
            side: phase.recorder.sole_pose(puller.q_ref, side) for side in ("left", "right")
        }
        steps = stance_steps(feet_now, handle(aim)[:2] + offset, max_step)
        poses = np.array([[f.x, f.y, f.yaw] for f in steps]).reshape(-1, 3)
        hit = [
            o
            for o in obstacles(aim)
            if poses.size and float(np.min(o.clearances(poses, sole)[0])) < 0.0
        ]
        outcome.replans.append(
            Replan(
                t0,
                0.0,
                "door turned",
                accepted=not hit,
                steps=len(steps),
                applied_at=None if hit else t0,
                detail="a footprint overlaps the leaf" if hit else "",
            )
        )
        if hit:
            outcome.reason = (
                f"the steps to pull the door from {math.degrees(start):.1f} to "
                f"{math.degrees(aim):.1f} deg put a foot on the leaf"
            )
            return outcome
        generator = PatternGenerator(
            feet_now["left"],
            feet_now["right"],
            zc=settings.zc,
            steps=steps,
            timing=settings.timing,
            dt=puller.dt,
        )
        c0 = generator.sample().com[:2]
        way = (steps[-1].x + steps[-2].x, steps[-1].y + steps[-2].y) if len(steps) > 1 else c0
        way = np.asarray(way) / (2.0 if len(steps) > 1 else 1.0) - c0
        while not generator.finished:
            sample = generator.sample()
            share = float(np.clip(np.dot(sample.com[:2] - c0, way) / max(way @ way, 1e-12), 0, 1))
            now = start + share * (aim - start)
            puller.hold(handle(now), now - grasped_at)
            if puller.tick(sample, None, generator.footprints):
                return fell()
            in_flight = generator.step_in_flight
            generator.tick()
            if in_flight is not None and generator.step_in_flight != in_flight:
                puller.landed(generator.plan[in_flight].side)
        puller.hold(handle(aim), aim - grasped_at)
        for k in range(round(SETTLE_MAX / puller.dt)):  # the CoM comes to rest
            sample = generator.sample()
            if puller.tick(sample, None, generator.footprints):
                return fell()
            generator.tick()
            still = float(np.linalg.norm(sample.com_velocity)) < REST_SPEED
            if k * puller.dt >= SETTLE and still and puller.hand_error < SETTLE_ERROR:
                break
    return outcome


def stance_steps(
    feet: dict[str, Footstep], goal: np.ndarray, max_step: tuple[float, float]
) -> tuple[Footstep, ...]:
    """The steps that move the stance of ``feet`` (its midpoint) to ``goal`` (2,) [m] at the
    same heading, each at most ``max_step`` (along, across the heading) [m]: a regular walk
    (`walk_footsteps`), the feet side by side at the end."""
    x, y, yaw = stance_midpoint(feet["left"].pose, feet["right"].pose)
    dx, dy = rot2(yaw).T @ (np.asarray(goal, dtype=float) - [x, y])
    n = max(2, math.ceil(abs(dx) / max_step[0]), math.ceil(abs(dy) / max_step[1]))
    return walk_footsteps(feet["left"], feet["right"], n, dx=dx / n, dy=dy / n)
