"""The scenario runner: plan, walk, control and simulate until the hand is on its target.

1. Perceive the target object (``ideal``: the simulator's ground truth) and plan footsteps and
   the final posture for its grasp point (Algorithm 1, `FootstepPlanner`); the initial plan is
   the first entry of ``replans``.
2. Stand ready: the CoM over the midpoint of the feet at the walking height, where the pattern
   generator starts (`standing_configuration`).
3. Walk: the pattern generator's feet and CoM drive the controller, the waist upright, the upper
   body held as it stands, the gaze on the object.
4. Reach (the paper's upper-body tasks "at the final step"): the feet stay, the CoM and the
   waist move to the final posture's (`ReachTransfer`), the posture task turns to the planner's
   final posture (the gaze leaves: the final posture looks where the planner made it look).
   Once they have arrived the hand is armed: it enters once the posture error is below its
   threshold.
5. Stop when the CoM has arrived, the hand task is in and its error is below ``stop_error``, and
   the robot has stopped; or at a fall, or at ``max_time``. Then close the hand.

The controller integrates its own configuration (``q_des`` feeds its next tick, as the stack of
tasks runs on HRP-2) and the simulator's joint servos track it; the kinematic simulator makes it
its state. On a simulator that measures foot forces (MuJoCo) the pattern's soles first go through
the foot force difference control (`FootForceDifference`), the stabilizer HRP-2 had in
firmware. The trace and the task error are measured on the simulated robot. The static target
is perceived once: with ``perception="ideal"`` it never moves, so no replanning is triggered.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import cast

import numpy as np
import pinocchio as pin

from locoman.control.controller import WholeBodyController, walking_waist
from locoman.control.gains import Gains
from locoman.control.reach_transfer import ReachTransfer
from locoman.control.stabilizer import FootForceDifference
from locoman.control.standing import standing_configuration
from locoman.errors import InvalidInput
from locoman.planning import Footstep, FootstepPlanner, Plan
from locoman.robots import SIDES, Robot
from locoman.scenarios.result import Replan, RunResult, Trace
from locoman.scenarios.scenario import Scenario
from locoman.sim.protocol import Simulator
from locoman.tasks.com_polygon import edge_distances
from locoman.walking import Footstep as WalkFootstep
from locoman.walking import PatternGenerator, Side, StepTiming, WalkSample


@dataclass(frozen=True)
class RunSettings:
    """How a scenario is run.

    Attributes:
        law: the controller's resolution law, ``hqp`` (joint limits hold: the planner's final
            postures sit on some of them) or ``projected`` (the paper's, no limits).
        gains: task gains (`Gains()` when None).
        walk_height: CoM height while walking [m]; low enough that the knees stay bent on the
            longest steps (JVRC-1: 0.78 m for 0.3 m strides).
        timing: step timing (`StepTiming()` when None: 0.7 s single, 0.1 s double support).
        reach_duration: time of the CoM transfer to the final posture's CoM [s].
        posture_threshold: posture error below which the hand task enters [rad].
        com_margin: the planner's margin of the final CoM inside the support polygon [m]; the
            transfer's ZMP overshoots the final CoM by about ``z_c / g * c''``.
        limit_margin: the posture reference is kept this far inside the joint limits [rad]
            (the planner's final postures sit on some of them).
        stop_error: the run stops once the hand task's error is below this [m] ...
        stop_speed: ... and every joint and base speed below this [rad/s, m/s].
        max_time: the run stops at this simulated time at the latest [s].
        stabilize: foot force difference control (`FootForceDifference`) on the walk's soles
            whenever the simulator measures foot forces (MuJoCo); False turns it off.
    """

    law: str = "hqp"
    gains: Gains | None = None
    walk_height: float = 0.78
    timing: StepTiming | None = None
    reach_duration: float = 3.0
    posture_threshold: float = 0.05
    com_margin: float = 0.04
    limit_margin: float = 0.05
    stop_error: float = 0.001
    stop_speed: float = 0.01
    max_time: float = 60.0
    stabilize: bool = True


class _Recorder:
    """Collects the trace, one sample per control period."""

    def __init__(self, robot: Robot):
        self.robot = robot
        self.data = robot.model.createData()  # the controller owns robot.data
        self.soles = {side: robot.frame_id(robot.sole_frame(side)) for side in SIDES}
        self.rows: dict[str, list] = {name: [] for name in Trace.__dataclass_fields__}

    def sole_pose(self, q: np.ndarray, side: str) -> Footstep:
        """Where the ``side`` sole is at ``q``: centre on the ground and heading."""
        pin.framesForwardKinematics(self.robot.model, self.data, q)
        M = self.data.oMf[self.soles[side]]
        yaw = math.atan2(M.rotation[1, 0], M.rotation[0, 0])
        return Footstep(side, float(M.translation[0]), float(M.translation[1]), yaw)

    def add(
        self,
        q: np.ndarray,
        sample: WalkSample,
        sim: Simulator,
        *,
        hand_error: float,
        posture_error: float,
        hand_active: bool,
    ) -> None:
        robot, data = self.robot, self.data
        com = pin.centerOfMass(robot.model, data, q, False)
        pin.updateFramePlacements(robot.model, data)
        zmp, polygon = sim.zmp(), sim.support_polygon()
        margin = math.nan
        if zmp is not None and len(polygon) >= 3:
            margin = float(np.min(edge_distances(polygon, zmp[:2])[0]))
        joints = q[7:]
        r = self.rows
        r["t"].append(sample.t)
        r["com"].append(np.array(com))
        r["com_ref"].append(sample.com)
        r["zmp_ref"].append(sample.zmp_ref)
        r["zmp"].append(zmp[:2] if zmp is not None else np.full(2, math.nan))
        r["zmp_margin"].append(margin)
        r["base_z"].append(float(q[2]))
        r["support"].append(sample.support)
        r["left_sole"].append(np.array(data.oMf[self.soles["left"]].translation))
        r["right_sole"].append(np.array(data.oMf[self.soles["right"]].translation))
        r["hand_error"].append(hand_error)
        r["posture_error"].append(posture_error)
        r["hand_active"].append(hand_active)
        r["joint_margin"].append(
            float(min(np.min(joints - robot.lower_limits), np.min(robot.upper_limits - joints)))
        )

    def trace(self) -> Trace:
        r = self.rows
        arrays = {
            name: np.array(values, dtype=bool if name == "hand_active" else float)
            for name, values in r.items()
            if name != "support"
        }
        for name, width in (("com", 3), ("com_ref", 3), ("zmp_ref", 2), ("zmp", 2)):
            arrays[name] = arrays[name].reshape(-1, width)
        for name in ("left_sole", "right_sole"):
            arrays[name] = arrays[name].reshape(-1, 3)
        return Trace(support=list(r["support"]), **arrays)


def run(
    scenario: Scenario,
    simulator: Simulator,
    *,
    sim_name: str,
    perception: str = "ideal",
    replan: str = "full",
    settings: RunSettings | None = None,
) -> RunResult:
    """Run ``scenario`` on ``simulator`` (built with the scenario's objects), from half-sitting
    at the origin; ``sim_name``, ``perception`` and ``replan`` are recorded in the result."""
    settings = RunSettings() if settings is None else settings
    wall_start = time.perf_counter()
    robot = simulator.robot
    recorder = _Recorder(robot)
    truth = simulator.object_state(scenario.target_object)  # ideal perception
    target = scenario.grasp_point(truth)
    planner = FootstepPlanner(robot, com_margin=settings.com_margin)
    plan = planner.plan(target, hand=scenario.hand, orientation=scenario.orientation)
    replans = [Replan(0.0, plan.timing_ms, "initial")]

    def result(**outcome: object) -> RunResult:
        return RunResult(
            scenario=scenario.name,
            sim=sim_name,
            perception=perception,
            replan=replan,
            law=settings.law,
            replans=replans,
            wall_time=time.perf_counter() - wall_start,
            **outcome,  # type: ignore[arg-type]
        )

    if not plan.reached:
        return result(
            success=False,
            fell=False,
            fall_reason=None,
            reason=f"plan {plan.status}: {plan.reason}",
            task_error=math.inf,
            sim_time=0.0,
            real_time_factor=0.0,
            footsteps_executed=list(plan.footsteps[:2]),
            grasp_point=target,
            hand_activation=None,
            grasped=False,
            trace=recorder.trace(),
        )
    loop = _walk_and_reach(scenario, simulator, plan, target, truth.position, settings, recorder)
    q = simulator.q_measured()
    palm = robot.frame_placement(robot.palm_frame(scenario.hand), q).translation
    grasp_point = scenario.grasp_point(simulator.object_state(scenario.target_object))
    task_error = float(np.linalg.norm(palm - grasp_point))
    status = simulator.status
    reason = loop.reason
    if not reason and task_error > scenario.tolerance:
        reason = (
            f"the palm ends {task_error * 100:.1f} cm from the grasp point "
            f"(tolerance {scenario.tolerance * 100:.1f} cm)"
        )
    grasped = not status.fallen and simulator.grasp(scenario.hand, scenario.target_object)
    return result(
        success=not reason,
        fell=status.fallen,
        fall_reason=status.fall_reason,
        reason=reason,
        task_error=task_error,
        sim_time=simulator.time,
        real_time_factor=simulator.time / loop.wall_time if loop.wall_time > 0 else 0.0,
        footsteps_executed=loop.footsteps,
        grasp_point=grasp_point,
        hand_activation=loop.controller.hand_activation,
        grasped=grasped,
        trace=recorder.trace(),
    )


@dataclass
class _Loop:
    controller: WholeBodyController
    footsteps: list[Footstep]
    reason: str
    wall_time: float


def _walk_and_reach(
    scenario: Scenario,
    simulator: Simulator,
    plan: Plan,
    target: np.ndarray,
    gaze: np.ndarray,
    settings: RunSettings,
    recorder: _Recorder,
) -> _Loop:
    """Stand ready, walk the plan, transfer the CoM and reach; the control loop."""
    robot = simulator.robot
    dt = simulator.params.control_period
    feet = {f.side: _walk_step(f) for f in plan.footsteps[:2]}
    steps = [_walk_step(f) for f in plan.footsteps[2:]]
    middle = (feet["left"].position + feet["right"].position) / 2.0
    com_start = np.array([middle[0], middle[1], settings.walk_height])
    try:
        q0 = standing_configuration(robot, robot.half_sitting(), com=com_start)
    except InvalidInput as e:
        raise InvalidInput(f"walk_height {settings.walk_height} m: {e}") from e
    simulator.reset(q0)
    generator = PatternGenerator(
        feet["left"],
        feet["right"],
        zc=settings.walk_height,
        steps=steps,
        timing=settings.timing,
        dt=dt,
    )
    controller = WholeBodyController(
        robot,
        hand=scenario.hand,
        law=settings.law,
        gains=settings.gains,
        dt=dt,
        posture_threshold=settings.posture_threshold,
    )
    foot_forces = getattr(simulator, "foot_forces", None) if settings.stabilize else None
    stabilizer = FootForceDifference(dt=dt) if foot_forces is not None else None
    q_ref = q0  # the controller integrates its own configuration; the servos track it
    controller.set_posture(q0)  # walk with the upper body as it stands
    controller.set_gaze_target(gaze)
    footsteps = list(plan.footsteps[:2])
    R_final = np.asarray(pin.Quaternion(plan.final_q[3:7]).toRotationMatrix())
    transfer: ReachTransfer | None = None
    armed = False
    reason = ""
    start = time.perf_counter()
    while True:
        sample = generator.sample() if transfer is None else transfer.sample(generator.time)
        if transfer is None and generator.finished:
            transfer = ReachTransfer(
                sample,
                waist_start=walking_waist(sample)[0],
                com=plan.com,
                waist=R_final,
                duration=settings.reach_duration,
            )
            controller.set_posture(_inside_limits(robot, plan.final_q, settings.limit_margin))
            controller.set_gaze_target(None)  # the final posture holds the gaze the planner gave
            controller.regulate_momentum(False)  # the reach is slow
        if transfer is not None and not armed and sample.t >= transfer.end_time:
            controller.set_hand_target(target, orientation=scenario.orientation)
            armed = True
        if stabilizer is not None and foot_forces is not None:
            sample = stabilizer.correct(sample, foot_forces())
        q = simulator.q_measured()
        controller.track(sample, waist=None if transfer is None else transfer.waist(sample.t))
        out = controller.step(q_ref)
        q_ref = out.q_des
        status = simulator.step(q_ref, qd_des=out.v)
        recorder.add(
            q,
            sample,
            simulator,
            hand_error=out.errors["hand"],
            posture_error=out.errors["posture"],
            hand_active=out.hand_active,
        )
        in_flight = generator.step_in_flight
        generator.tick()  # after the walk, only its clock moves on
        if in_flight is not None and generator.step_in_flight != in_flight:
            side = generator.plan[in_flight].side
            footsteps.append(recorder.sole_pose(simulator.q_measured(), side))
        if status.fallen:
            reason = f"the robot fell at t = {status.fall_time:.2f} s: {status.fall_reason}"
            break
        if (
            transfer is not None
            and sample.t >= transfer.end_time
            and controller.activation.ramp.value(sample.t) == 1.0
            and out.errors["hand"] < settings.stop_error
            and float(np.max(np.abs(out.v))) < settings.stop_speed
        ):
            break
        if simulator.time >= settings.max_time:
            reason = f"the hand did not settle on its target within {settings.max_time:g} s"
            break
    return _Loop(controller, footsteps, reason, time.perf_counter() - start)


def _walk_step(footstep: Footstep) -> WalkFootstep:
    """A plan's footprint as the pattern generator's (which checks the side)."""
    return WalkFootstep(cast(Side, footstep.side), footstep.x, footstep.y, footstep.yaw)


def _inside_limits(robot: Robot, q: np.ndarray, margin: float) -> np.ndarray:
    """``q`` with its joint angles at least ``margin`` [rad] inside the joint limits."""
    out = np.array(q, dtype=float)
    out[7:] = np.clip(out[7:], robot.lower_limits + margin, robot.upper_limits - margin)
    return out
