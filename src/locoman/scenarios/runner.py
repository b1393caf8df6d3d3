"""The scenario runner: perceive, plan, walk while replanning, control and simulate until the
hand is on its target.

1. Stand ready: the CoM over the midpoint of the feet at the walking height, where the pattern
   generator starts (`standing_configuration`).
2. Perceive the target object (`Perception`: ``ideal``, ``noisy`` or ``camera``, at
   ``perception_rate`` of simulated time) and plan footsteps and the final posture for its
   grasp point (Algorithm 1, `FootstepPlanner`); the initial plan is the first entry of
   ``replans``. A target the scene hides from the cameras (`Scenario.visible`) is taken to
   be at `Scenario.assumed_position` until first seen; that sighting asks for a replan.
3. Walk: the pattern generator's feet and CoM drive the controller, the waist upright, the upper
   body held as it stands, the gaze on the latest estimate (on the point the cameras measure,
   `TargetModel.seen_point`: a door's handle, not its hinge; `Scenario.gaze_point`). Replanning
   in the loop (`OnlinePlan`): each landing re-roots the replanner at the measured sole pose
   and asks for a replan; the `ReplanTrigger` asks for one when the estimate's grasp point has
   moved enough (a falling balloon does not move its catch point); a new plan reaches the
   pattern generator once its compute time has passed in simulated time.
4. Reach (the paper's upper-body tasks "at the final step"): the feet stay, the CoM and the
   waist move to the latest plan's final posture (`ReachTransfer`), the posture task turns to
   that posture (the gaze leaves: the final posture looks where the planner made it look).
   Once they have arrived the hand is armed on the latest estimate's grasp point; it enters
   once the posture error is below its threshold. At each perception update the hand target
   is the latest estimate's grasp point, less the offset of the measured palm from the
   controller's (what the servos leave off: none in the kinematic simulator).
5. Stop when the CoM has arrived, the hand task is in and its error is below ``stop_error``, and
   the robot has stopped (unless the scenario ends itself: `Scenario.ends_when_settled`); or at
   a `Scenario.watch` verdict, judged in the simulated world after every control period (a
   caught balloon); or at a fall, or at ``max_time``. Then close the hand (one hand only).

The controller integrates its own configuration (``q_des`` feeds its next tick, as the stack of
tasks runs on HRP-2) and the simulator's joint servos track it; the kinematic simulator makes it
its state. On a simulator that measures foot forces and the robot's state (MuJoCo) the
pattern's sample first goes through the `WalkingStabilizer` (foot force difference control, the
stabilizer HRP-2 had in firmware, and DCM feedback on the commanded CoM) while walking; for the
reach it is released, its corrections fading to zero over the transfer (with the CoM over one
foot it unloaded the other and the robot crept about its stance foot). The trace and the task
error are measured on the simulated robot.

The replanner is re-rooted at the landed sole's pose in the controller's configuration, which
the kinematic simulator makes its state: where the pattern put the foot, landing drift
included. On MuJoCo the physical sole also slips from it by millimetres to centimetres; that
offset is not fed back into the plan, as the controller runs on its own integrated
configuration, whose feet stay on the pattern's footprints: a final posture re-rooted at the
physical pose is one the controller's feet cannot take (seen with ``--drift 0.01``: the
posture error stuck at 0.1 rad, so the hand never entered). The palm correction of the reach
takes up the physical offset instead. ``footsteps_executed`` are the physical poses. Scripted
disturbances (`ObjectMove`, `StepDrift`) move the object and displace the landings.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, replace

import numpy as np
import pinocchio as pin

from locoman.control.controller import WholeBodyController, walking_waist
from locoman.control.gains import Gains
from locoman.control.reach_transfer import ReachTransfer
from locoman.control.standing import standing_configuration
from locoman.control.walking_stabilizer import MeasuredRobot, WalkingStabilizer
from locoman.errors import InvalidInput
from locoman.perception.filter import ReplanTrigger
from locoman.perception.pipeline import Estimate
from locoman.planning import Footstep, FootstepPlanner, Replanner
from locoman.robots import SIDES, Robot
from locoman.scenarios.disturbances import ObjectMove, StepDrift
from locoman.scenarios.online import OnlinePlan
from locoman.scenarios.perceive import Perception
from locoman.scenarios.phase import AfterGrasp
from locoman.scenarios.result import Replan, RunResult, Trace
from locoman.scenarios.scenario import Scenario, Verdict
from locoman.sim.object_motion import set_object_state
from locoman.sim.objects import ObjectState
from locoman.sim.protocol import Simulator
from locoman.tasks import Obstacle
from locoman.tasks.both_hands import palm_point
from locoman.tasks.com_polygon import edge_distances
from locoman.walking import PatternGenerator, StepTiming, WalkSample

Observer = Callable[[Sequence[Footstep]], None]
"""Called after every control period with the footprints being walked (e.g. a video)."""


@dataclass(frozen=True)
class RunSettings:
    """How a scenario is run.

    Attributes:
        law: the controller's resolution law, ``hqp`` (joint limits hold: the planner's final
            postures sit on some of them) or ``projected`` (the paper's, no limits).
        gains: task gains (`Gains()` when None).
        walk_height: CoM height while walking [m] (None: the robot profile's
            ``walking.com_height``, low enough that the knees stay bent on the longest steps).
        timing: step timing (None: the profile's single and double support times).
        reach_duration: time of the CoM transfer to the final posture's CoM [s].
        posture_threshold: posture error below which the hand task enters [rad].
        com_margin: the planner's margin of the final CoM inside the support polygon [m]; the
            transfer's ZMP overshoots the final CoM by about ``z_c / g * c''``.
        limit_margin: the posture reference is kept this far inside the joint limits [rad]
            (the planner's final postures sit on some of them).
        stop_error: the run stops once the hand task's error is below this [m] ...
        stop_speed: ... and every joint and base speed below this [rad/s, m/s].
        max_time: the run stops at this simulated time at the latest [s].
        stabilize: the `WalkingStabilizer` on the pattern's samples whenever the simulator
            measures foot forces and the robot's state (MuJoCo), released for the reach (its
            corrections fade out over the transfer); False turns it off.
        step_margin: the planner's step limits shrink by this much (m, rad): a sole slips by
            a millimetre or so when it lands in MuJoCo, and the executed steps must stay
            within the limits.
        perception_rate: perception updates per second of simulated time [Hz].
        occluded: once the palm is this close to the grasp point [m], the hand hides the
            object from the cameras (seen in MuJoCo: the estimate sinks by 2 to 4 cm as the
            palm covers the top of the ball): perception no longer moves the goal.
        replan_budget_ms: wall-time budget of each replan [ms] (None: the strategy's
            default, a stepping period for ``timeout``, none for the others).
    """

    law: str = "hqp"
    gains: Gains | None = None
    walk_height: float | None = None
    timing: StepTiming | None = None
    reach_duration: float = 3.0
    posture_threshold: float = 0.05
    com_margin: float = 0.04
    limit_margin: float = 0.05
    stop_error: float = 0.001
    stop_speed: float = 0.01
    max_time: float = 60.0
    stabilize: bool = True
    step_margin: tuple[float, float] = (0.005, 0.01)
    perception_rate: float = 10.0
    occluded: float = 0.3
    replan_budget_ms: float | None = None

    @property
    def zc(self) -> float:
        """The walking CoM height [m], once `for_robot` has filled it."""
        if self.walk_height is None:
            raise InvalidInput("RunSettings.walk_height is unset: pass them through for_robot")
        return self.walk_height


def for_robot(settings: RunSettings, robot: Robot) -> RunSettings:
    """``settings`` with the walking height and step timing left to the robot filled from
    its profile."""
    walking = robot.description.walking
    return replace(
        settings,
        walk_height=walking.com_height if settings.walk_height is None else settings.walk_height,
        timing=settings.timing
        or StepTiming(single_support=walking.single_support, double_support=walking.double_support),
    )


class _Recorder:
    """Collects the trace, one sample per control period."""

    def __init__(self, robot: Robot):
        self.robot = robot
        self.data = robot.model.createData()  # the controller owns robot.data
        self.soles = {side: robot.frame_id(robot.sole_frame(side)) for side in SIDES}
        self.rows: dict[str, list] = {name: [] for name in Trace.__dataclass_fields__}

    def palm(self, q: np.ndarray, hand: str) -> np.ndarray:
        """(3,) world position of the ``hand``'s palm point at ``q`` (`palm_point`) [m]."""
        pin.framesForwardKinematics(self.robot.model, self.data, q)
        return palm_point(self.robot, self.data, hand)

    def sole_pose(self, q: np.ndarray, side: str) -> Footstep:
        """Where the ``side`` sole is at ``q``: centre on the ground and heading."""
        pin.framesForwardKinematics(self.robot.model, self.data, q)
        M = self.data.oMf[self.soles[side]]
        yaw = math.atan2(M.rotation[1, 0], M.rotation[0, 0])
        return Footstep.at(side, np.array([M.translation[0], M.translation[1], yaw]))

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
    seed: int = 0,
    move: ObjectMove | None = None,
    drift: float = 0.0,
    observer: Observer | None = None,
) -> RunResult:
    """Run ``scenario`` on ``simulator`` (built with the scenario's objects), from half-sitting
    at the origin.

    Args:
        scenario, simulator: what runs where; ``sim_name`` is recorded in the result.
        perception: the target estimator (`make_estimator`), at ``settings.perception_rate``.
        replan: the replanning strategy (`locoman.planning.replanner.STRATEGIES`).
        settings: how to run (`RunSettings()` when None).
        seed: seed of the perception noise and of the landing drift.
        move: the target object's scripted roll during the walk, if any.
        drift: scale of the landing errors [m, rad] (`StepDrift`).
        observer: called after every control period of the walk and reach with the
            footprints being walked (`Observer`; a video recorder, for instance).
    """
    robot = simulator.robot
    settings = for_robot(RunSettings() if settings is None else settings, robot)
    wall_start = time.perf_counter()
    recorder = _Recorder(robot)
    step_drift = StepDrift(drift, seed=seed)
    q0 = _ready(robot, recorder, settings)
    simulator.reset(q0)
    target_object = next(o for o in scenario.objects() if o.name == scenario.target_object)
    sensing = Perception(
        perception,
        simulator,
        scenario.target_object,
        target=scenario.camera_target(),
        radius=float(getattr(target_object, "radius", 0.1)),
        rate=settings.perception_rate,
        seed=seed,
    )
    replans: list[Replan] = []

    def result(**outcome: object) -> RunResult:
        sensing.close()
        return RunResult(
            scenario=scenario.name,
            sim=sim_name,
            perception=perception,
            replan=replan,
            law=settings.law,
            replans=replans,
            perception_updates=sensing.updates,
            in_view=sensing.in_view_fraction(),
            drift=drift,
            move=None if move is None else asdict(move),
            wall_time=time.perf_counter() - wall_start,
            **outcome,  # type: ignore[arg-type]
        )

    def failed(reason: str, footsteps: list[Footstep], target: np.ndarray) -> RunResult:
        return result(
            success=False,
            fell=False,
            fall_reason=None,
            reason=reason,
            task_error=math.inf,
            sim_time=0.0,
            real_time_factor=0.0,
            footsteps_executed=footsteps,
            grasp_point=target,
            hand_activation=None,
            grasped=False,
            trace=recorder.trace(),
        )

    estimate = sensing.update(0.0)
    start_feet = [recorder.sole_pose(q0, side) for side in SIDES]
    goal = _sighted(scenario, sensing, estimate)
    trigger = ReplanTrigger()  # its first update, once the target is in sight, asks a replan
    if goal is not None and estimate is not None:
        trigger.update(0.0, _grasp_point(scenario, goal), estimate.covariance)
    else:
        goal = scenario.assumed_position()  # hidden: head for where it should be
    if goal is None:
        truth = scenario.grasp_point(simulator.object_state(scenario.target_object))
        return failed(
            f"{perception} perception did not find the target at start", start_feet, truth
        )
    target = _grasp_point(scenario, goal)
    planner = FootstepPlanner(
        robot, com_margin=settings.com_margin, step_margin=settings.step_margin
    )
    plan = planner.plan(
        target,
        hand=scenario.hand,
        orientation=scenario.orientation,
        obstacles=_obstacles(scenario, goal),
    )
    replans.append(Replan(0.0, plan.timing_ms, "initial", steps=plan.steps, applied_at=0.0))
    if not plan.reached:
        return failed(f"plan {plan.status}: {plan.reason}", list(plan.footsteps[:2]), target)
    replanner = Replanner(planner, plan, strategy=replan, locked=min(1, plan.steps))
    loop = _walk_and_reach(
        scenario,
        simulator,
        replanner,
        _Sensing(sensing, trigger, goal, move),
        step_drift,
        settings,
        recorder,
        observer,
    )
    replans.extend(loop.replans)
    task_error, grasp_point = _task_error(scenario, simulator, recorder)
    status = simulator.status
    reason = loop.reason
    measured: dict[str, float] = {}
    if loop.verdict is not None:  # the scenario judged the run from the world
        task_error = loop.verdict.task_error
        measured.update(loop.verdict.extra)
    elif not reason and task_error > scenario.tolerance:
        reason = (
            f"the palm ends {task_error * 100:.1f} cm from the grasp point "
            f"(tolerance {scenario.tolerance * 100:.1f} cm)"
        )
    grasped = (
        not status.fallen
        and scenario.hand in SIDES  # two palms hold by pressing, not by a grasp
        and simulator.grasp(scenario.hand, scenario.target_object)
    )
    footsteps = loop.footsteps
    if not reason and loop.transfer is not None:
        phase = AfterGrasp(
            simulator,
            loop.controller,
            loop.q_ref,
            loop.transfer,
            recorder,
            planner,
            settings,
            grasped=grasped,
            observer=observer,
        )
        outcome = scenario.after_grasp(phase)
        if outcome is not None:  # the scenario's phase judges the run from the world
            reason, footsteps = outcome.reason, footsteps + outcome.footsteps
            replans.extend(outcome.replans)
            measured.update(outcome.extra)
            task_error, grasp_point = _task_error(scenario, simulator, recorder)
            status = simulator.status
    return result(
        success=not reason,
        fell=status.fallen,
        fall_reason=status.fall_reason,
        reason=reason,
        task_error=task_error,
        sim_time=simulator.time,
        real_time_factor=simulator.time / loop.wall_time if loop.wall_time > 0 else 0.0,
        footsteps_executed=footsteps,
        grasp_point=grasp_point,
        hand_activation=loop.controller.hand_activation,
        grasped=grasped,
        trace=recorder.trace(),
        measured=measured,
    )


@dataclass
class _Sensing:
    """Perception, the replan trigger, the latest goal (the object's estimated position) [m]
    and the object's scripted move."""

    perception: Perception
    trigger: ReplanTrigger
    goal: np.ndarray
    move: ObjectMove | None


@dataclass
class _Loop:
    controller: WholeBodyController
    footsteps: list[Footstep]
    replans: list[Replan]
    reason: str
    wall_time: float
    q_ref: np.ndarray
    transfer: ReachTransfer | None
    verdict: Verdict | None


def _ready(robot: Robot, recorder: _Recorder, settings: RunSettings) -> np.ndarray:
    """The standing configuration the walk starts from: the CoM over the midpoint of the feet
    at half-sitting, at the walking height."""
    q_half = robot.half_sitting()
    middle = np.mean([_xy(recorder.sole_pose(q_half, side)) for side in SIDES], axis=0)
    try:
        return standing_configuration(
            robot, q_half, com=np.array([middle[0], middle[1], settings.zc])
        )
    except InvalidInput as e:
        raise InvalidInput(f"walk_height {settings.zc} m: {e}") from e


def _xy(footstep: Footstep) -> np.ndarray:
    return np.array([footstep.x, footstep.y])


def _task_error(
    scenario: Scenario, simulator: Simulator, recorder: _Recorder
) -> tuple[float, np.ndarray]:
    """Distance from the palm point (`palm_point`) to the grasp point in the simulated world
    [m], and that grasp point (3,) [m]."""
    palm = recorder.palm(simulator.q_measured(), scenario.hand)
    grasp_point = scenario.grasp_point(simulator.object_state(scenario.target_object))
    return float(np.linalg.norm(palm - grasp_point)), grasp_point


def _sighted(
    scenario: Scenario, perception: Perception, estimate: Estimate | None
) -> np.ndarray | None:
    """The estimated position of the target object [m] if there is one and the scene leaves
    the object in sight of the cameras (`Scenario.visible`), else None."""
    if estimate is None or estimate.position is None:
        return None
    eye = perception.eye()
    truth = perception.simulator.object_state(scenario.target_object).position
    return estimate.position if scenario.visible(eye, np.asarray(truth, dtype=float)) else None


def _gaze(scenario: Scenario, sensing: _Sensing) -> np.ndarray:
    """Where to look for the latest goal: the point of it the cameras measure
    (`TargetModel.seen_point`), as the scenario looks at it (`Scenario.gaze_point`) [m]."""
    return scenario.gaze_point(
        sensing.perception.eye(), sensing.perception.target.seen_point(sensing.goal)
    )


def _obstacles(scenario: Scenario, position: np.ndarray) -> list[Obstacle]:
    """The scene's ground obstacles and the ground the target object covers at ``position``
    (`Scenario.footprint`) [m]."""
    return [*scenario.obstacles(), *scenario.footprint(position)]


def _grasp_point(scenario: Scenario, position: np.ndarray) -> np.ndarray:
    """The grasp point of the target object estimated at ``position`` [m]."""
    state = ObjectState(scenario.target_object, position, np.eye(3), np.zeros(3))
    return scenario.grasp_point(state)


def _walk_and_reach(
    scenario: Scenario,
    simulator: Simulator,
    replanner: Replanner,
    sensing: _Sensing,
    drift: StepDrift,
    settings: RunSettings,
    recorder: _Recorder,
    observer: Observer | None,
) -> _Loop:
    """Walk the plan, replanning as the feet land and the target moves, transfer the CoM and
    reach; the control loop."""
    robot = simulator.robot
    dt = simulator.params.control_period
    plan = replanner.plan
    feet = {f.side: f for f in plan.footsteps[:2]}
    generator = PatternGenerator(
        feet["left"],
        feet["right"],
        zc=settings.zc,
        steps=plan.footsteps[2:],
        timing=settings.timing,
        dt=dt,
    )
    online = OnlinePlan(replanner, generator, drift=drift, budget_ms=settings.replan_budget_ms)
    controller = WholeBodyController(
        robot,
        hand=scenario.hand,
        law=settings.law,
        gains=settings.gains,
        dt=dt,
        posture_threshold=settings.posture_threshold,
    )
    measured = simulator if settings.stabilize and isinstance(simulator, MeasuredRobot) else None
    stabilizer = WalkingStabilizer(robot, zc=settings.zc, dt=dt)
    q_ref = simulator.q_measured()  # the controller integrates its own configuration
    controller.set_posture(q_ref)  # walk with the upper body as it stands
    controller.set_gaze_target(_gaze(scenario, sensing))
    footsteps = list(plan.footsteps[:2])
    move_start = np.asarray(simulator.object_state(scenario.target_object).position, dtype=float)
    transfer: ReachTransfer | None = None
    armed = False
    reason = ""
    verdict = None
    start = time.perf_counter()
    while True:
        t = generator.time
        if sensing.move is not None and sensing.move.active(t):
            set_object_state(simulator, scenario.target_object, *sensing.move.state(move_start, t))
        estimate = sensing.perception.update(t)
        if estimate is not None:
            palm = recorder.palm(q_ref, scenario.hand)
            goal = _grasp_point(scenario, sensing.goal)
            near = float(np.linalg.norm(palm - goal)) < settings.occluded
            hidden = scenario.hand_hides_target and near
            seen = _sighted(scenario, sensing.perception, estimate)
            if seen is not None and not hidden:
                sensing.goal = seen
                moved = sensing.trigger.update(t, _grasp_point(scenario, seen), estimate.covariance)
                if transfer is None:
                    controller.set_gaze_target(_gaze(scenario, sensing))
                    if moved:
                        online.set_target(
                            _grasp_point(scenario, sensing.goal),
                            obstacles=_obstacles(scenario, sensing.goal),
                        )
            if armed:  # the latest goal, less what the servos leave off the palm
                off = recorder.palm(simulator.q_measured(), scenario.hand) - palm
                target = _grasp_point(scenario, sensing.goal) - off
                controller.set_hand_target(target, orientation=scenario.orientation)
        if transfer is None:
            online.tick(t)
        sample = generator.sample() if transfer is None else transfer.sample(generator.time)
        if transfer is None and generator.finished:
            final = online.plan
            R_final = np.asarray(pin.Quaternion(final.final_q[3:7]).toRotationMatrix())
            transfer = ReachTransfer(
                sample,
                waist_start=walking_waist(sample)[0],
                com=final.com,
                waist=R_final,
                duration=settings.reach_duration,
            )
            controller.set_posture(_inside_limits(robot, final.final_q, settings.limit_margin))
            controller.set_gaze_target(None)  # the final posture holds the gaze the planner gave
            controller.regulate_momentum(False)  # the reach is slow
            stabilizer.release(sample.t, settings.reach_duration)  # it stabilizes the walk
        if transfer is not None and not armed and sample.t >= transfer.end_time:
            target = _grasp_point(scenario, sensing.goal)  # the latest estimate
            controller.set_hand_target(target, orientation=scenario.orientation)
            armed = True
        if measured is not None:
            sample = stabilizer.correct(sample, measured)
        q = simulator.q_measured()
        controller.track(sample, waist=None if transfer is None else transfer.waist(sample.t))
        out = controller.step(q_ref)
        q_ref = out.q_des
        status = simulator.step(q_ref, qd_des=out.v)
        if observer is not None:
            observer(generator.footprints)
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
            held = recorder.sole_pose(q_ref, side)  # where the controller holds it, see above
            online.on_landed(generator.time, in_flight, side, (held.x, held.y, held.yaw))
        verdict = scenario.watch(simulator)
        if status.fallen:
            reason = f"the robot fell at t = {status.fall_time:.2f} s: {status.fall_reason}"
            break
        if verdict is not None:
            reason = verdict.reason
            break
        if (
            scenario.ends_when_settled
            and transfer is not None
            and sample.t >= transfer.end_time
            and controller.activation.ramp.value(sample.t) == 1.0
            and out.errors["hand"] < settings.stop_error
            and float(np.max(np.abs(out.v))) < settings.stop_speed
        ):
            break
        if simulator.time >= settings.max_time:
            reason = f"the hand did not settle on its target within {settings.max_time:g} s"
            break
    return _Loop(
        controller,
        footsteps,
        online.records,
        reason,
        time.perf_counter() - start,
        q_ref,
        transfer,
        verdict,
    )


def _inside_limits(robot: Robot, q: np.ndarray, margin: float) -> np.ndarray:
    """``q`` with its joint angles at least ``margin`` [rad] inside the joint limits."""
    out = np.array(q, dtype=float)
    out[7:] = np.clip(out[7:], robot.lower_limits + margin, robot.upper_limits - margin)
    return out
