"""The scenario runner: the pipeline of a run, from standing to the result.

1. Ready: the CoM over the midpoint of the feet at the walking height, where the pattern
   generator starts (`standing_configuration`), turned by ``start_yaw`` about the origin.
2. Look: perceive the target object (`Perception`: ``ideal``, ``noisy`` or ``camera``, at the
   perception settings' ``rate`` of simulated time) into the run's `Goal` (`Sensing`) on the
   control loop, standing, searching for it by the gaze and by turning in place until seen
   (`LookPhase`; "not found" after the whole search). A target the scene hides from the
   cameras (`Scenario.visible`) is taken to be at `Scenario.assumed_position` until first
   seen; that sighting asks for a replan.
3. Plan footsteps and the final posture for the goal's grasp point (Algorithm 1,
   `FootstepPlanner`, from where the look left the robot); the initial plan is the first entry
   of ``replans``.
4. Phases on one `ControlLoop` (`locoman.scenarios.phases`): the walk, replanning online
   (`WalkPhase`), then the reach (`ReachPhase`), again from the stance when the goal leaves
   its reach (`Approach`), the scenario's watch judged after every period (`Watch`: a caught
   balloon); then the hand closes (one hand only) and the
   scenario's phase after the grasp, if any, runs on the same loop (`Scenario.after_grasp`:
   the door's pull).
5. The result, measured in the simulated world (`RunResult`).

The controller integrates its own configuration and the simulator's servos track it (the
kinematic simulator makes it its state). The replanner is re-rooted at the landed sole's pose
in the controller's configuration, where the pattern put the foot, landing drift included. On
MuJoCo the physical sole also slips from it by millimetres to centimetres; that offset is not
fed back into the plan, as the controller's feet stay on the pattern's footprints: a final
posture re-rooted at the physical pose is one the controller's feet cannot take (seen with
``--drift 0.01``: the posture error stuck at 0.1 rad, so the hand never entered). The palm
correction of the reach takes up the physical offset instead. ``footsteps_executed`` are the
physical poses. Scripted disturbances (`ObjectMove`, `StepDrift`) move the object (written
after every control period by a watch, `ScriptedRoll`) and displace the landings.
"""

from __future__ import annotations

import time
from collections.abc import Sequence

import numpy as np

from locoman.control.controller import WholeBodyController
from locoman.errors import InvalidInput
from locoman.planning import FootstepPlanner
from locoman.robots import SIDES
from locoman.robots.knees import bent_knee_limits
from locoman.scenarios.disturbances import ObjectMove, StepDrift
from locoman.scenarios.loop import AfterGrasp, ControlLoop, Observer
from locoman.scenarios.perceive import Perception
from locoman.scenarios.phases.approach import Approach
from locoman.scenarios.phases.look import LookPhase
from locoman.scenarios.phases.search import floor_search
from locoman.scenarios.phases.watch import Watch
from locoman.scenarios.recorder import Recorder
from locoman.scenarios.report import RunReport
from locoman.scenarios.result import Replan, ReplanEvent, RunResult
from locoman.scenarios.scenario import Scenario
from locoman.scenarios.scenery import Scenery
from locoman.scenarios.scripted_roll import ScriptedRoll
from locoman.scenarios.sensing import Sensing
from locoman.scenarios.settings import RunSettings
from locoman.scenarios.start import check_start_yaw, ready, turned
from locoman.sim.protocol import Simulator
from locoman.walking import PatternGenerator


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
    observers: Sequence[Observer] = (),
    scenery: Scenery | None = None,
    start_yaw: float = 0.0,
) -> RunResult:
    """Run ``scenario`` on ``simulator`` (built with the scenario's objects), from half-sitting
    at the origin, turned by ``start_yaw`` (see the module).

    Args:
        scenario, simulator: what runs where; ``sim_name`` is recorded in the result.
        perception: the target estimator (`make_estimator`).
        replan: the replanning strategy (`locoman.planning.replanner.STRATEGIES`).
        settings: how to run (`RunSettings()` when None).
        seed: seed of the perception noise and of the landing drift.
        move: the target object's scripted roll, if any.
        drift: scale of the landing errors [m, rad] (`StepDrift`).
        observers: called after every control period (`Observer`: a video, a progress bar).
        scenery: the light and distractor of the camera images (`Scenery`; the simulator's
            model must already hold them, `make_simulator`).
        start_yaw: the robot's heading at the start [rad], in [-pi, pi] (`START_YAW`): the
            ready posture turned about the vertical through the origin.
    """
    settings = (RunSettings() if settings is None else settings).for_robot(simulator.robot)
    law = settings.control.law
    report = RunReport(
        scenario,
        sim_name,
        perception,
        replan,
        law,
        drift,
        move,
        time.perf_counter(),
        slowdown=settings.replanning.slowdown,
    )
    robot = simulator.robot
    recorder = Recorder(robot)
    # 1. ready
    q0 = turned(
        ready(robot, settings.control.zc),
        check_start_yaw(start_yaw, scenario.max_start_yaw, scenario.name),
    )
    simulator.reset(q0)
    start_feet = [recorder.sole_pose(q0, side) for side in SIDES]
    control = settings.control
    controller = WholeBodyController(
        robot,
        hand=scenario.hand,
        law=control.law,
        gains=control.gains,
        dt=simulator.params.control_period,
        posture_threshold=control.posture_threshold,
        reachable_damping=control.reachable_damping,
        loop_gain=control.loop_gain,
    )
    loop = ControlLoop(
        simulator, controller, settings=control, recorder=recorder, observers=observers
    )
    loop.watches.append(Watch(scenario, simulator))
    if move is not None:  # written after every period, whatever the phase (class 44)
        roll = ScriptedRoll(scenario, simulator, recorder, move)
        loop.watches.append(roll)
        roll.tick(loop.t)
    loop_start = time.perf_counter()
    # 2. perceive: look, and search until seen (`LookPhase`)
    sensing = _sensing(
        scenario, simulator, recorder, perception, settings, seed=seed, scenery=scenery
    )
    standing = PatternGenerator(
        *start_feet, zc=control.zc, timing=control.timing, dt=simulator.params.control_period
    )
    search = None
    if scenario.search_floor is not None:  # the floor the target may lie on, all around
        near, far = scenario.search_floor
        radius = float(getattr(scenario, "radius", 0.1))
        try:
            search = floor_search(robot, q0, radius=radius, near=near, far=far)
        except InvalidInput:  # cameras that cannot show it (no neck): the default pattern
            search = None
    else:
        search = scenario.search_pattern
    look = LookPhase(loop, sensing, standing, search, settings.planner.step_margin)
    looked = loop.run(look)
    first = look.goal
    if first is None or looked.reason:
        truth = scenario.grasp_point(simulator.object_state(scenario.target_object))
        feet = [*start_feet, *loop.footsteps]
        return report.failed(sensing, recorder, looked.reason, feet, truth, [], simulator)
    # 3. plan, from where the look left the robot (half-sitting at the origin if it did not move)
    planner = FootstepPlanner(
        robot,
        com_margin=settings.planner.com_margin,
        step_margin=settings.planner.step_margin,
        joint_margin=settings.control.limit_margin,  # the posture reference is the plan's
    )
    limits = planner.joint_limits
    bend = settings.planner.knee_bend
    limits.set_target(bent_knee_limits(robot, limits.lower, limits.upper, bend, loop.q_ref))
    moved = loop.periods > 0 or start_yaw != 0.0
    plan = planner.plan(
        first.grasp_point,
        hand=scenario.hand,
        orientation=scenario.orientation,
        obstacles=first.ground,
        q_start=loop.q_ref if moved else None,
        grasp_stance=scenario.grasp_stance,
    )
    initial = Replan(loop.t, plan.timing_ms, "initial", steps=plan.steps, applied_at=loop.t)
    origin = [*start_feet, *loop.footsteps] if loop.periods > 0 else list(plan.footsteps[:2])
    if not plan.reached:
        why = f"plan {plan.status}: {plan.reason}"
        return report.failed(
            sensing, recorder, why, origin, first.grasp_point, [initial], simulator
        )
    # 4. phases
    loop.record(ReplanEvent(initial, plan))
    approach = Approach(
        loop,
        sensing,
        planner,
        plan,
        settings=settings,
        strategy=replan,
        drift=StepDrift(drift, seed=seed),
        standing=q0,
        generator=standing if loop.periods > 0 else None,
        search=search,
    )
    loop_start = time.perf_counter()
    verdict = loop.run(approach)
    reach = approach.reach
    loop_time = time.perf_counter() - loop_start
    loop.watches.clear()
    task_error, grasp_point = _task_error(scenario, simulator, recorder)
    reason, measured = verdict.reason, dict(verdict.extra)
    if verdict.task_error is not None:  # the scenario judged the run from the world
        task_error = verdict.task_error
    elif not reason and task_error > scenario.tolerance:
        reason = (
            f"the palm ends {task_error * 100:.1f} cm from the grasp point "
            f"(tolerance {scenario.tolerance * 100:.1f} cm)"
        )
    grasped = (
        not simulator.status.fallen
        and scenario.hand in SIDES  # two palms hold by pressing, not by a grasp
        and simulator.grasp(scenario.hand, scenario.target_object)
    )
    after = (
        None
        if reason or reach is None
        else scenario.after_grasp(
            AfterGrasp(loop, reach.held(), grasped, settings.planner.step_margin)
        )
    )
    if after is not None:  # the scenario's phase judges the run from the world
        outcome = loop.run(after)
        reason = outcome.reason
        measured.update(outcome.extra)
        task_error, grasp_point = _task_error(scenario, simulator, recorder)
    # 5. result
    status = simulator.status
    return report.result(
        sensing,
        recorder,
        success=not reason,
        fell=status.fallen,
        fall_reason=status.fall_reason,
        reason=reason,
        task_error=task_error,
        sim_time=simulator.time,
        real_time_factor=simulator.time / loop_time if loop_time > 0 else 0.0,
        footsteps_executed=[*origin, *loop.footsteps[len(origin) - 2 :]],
        footsteps_commanded=[*origin, *loop.commanded[len(origin) - 2 :]],
        footsteps_held=[*origin, *loop.held[len(origin) - 2 :]],
        replans=loop.replans,
        grasp_point=grasp_point,
        hand_activation=controller.hand_activation,
        grasped=grasped,
        measured=measured,
    )


def _sensing(
    scenario: Scenario,
    simulator: Simulator,
    recorder: Recorder,
    perception: str,
    settings: RunSettings,
    *,
    seed: int,
    scenery: Scenery | None = None,
) -> Sensing:
    """The run's perception ``perception`` of the scenario's target object, at the perception
    settings' rate, seeded by ``seed``."""
    target_object = next(o for o in scenario.objects() if o.name == scenario.target_object)
    eyes = Perception(
        perception,
        simulator,
        scenario.target_object,
        target=scenario.camera_target(),
        radius=float(getattr(target_object, "radius", 0.1)),
        rate=settings.perception.rate,
        seed=seed,
        scenery=scenery,
    )
    return Sensing(
        scenario,
        eyes,
        recorder,
        occluded=settings.perception.occluded,
        lost_after=settings.perception.lost_after,
    )


def _task_error(
    scenario: Scenario, simulator: Simulator, recorder: Recorder
) -> tuple[float, np.ndarray]:
    """Distance from the palm point (`palm_point`) to the grasp point in the simulated world
    [m], and that grasp point (3,) [m]."""
    palm = recorder.palm(simulator.q_measured(), scenario.hand)
    grasp_point = scenario.grasp_point(simulator.object_state(scenario.target_object))
    return float(np.linalg.norm(palm - grasp_point)), grasp_point
