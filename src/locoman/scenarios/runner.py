"""The scenario runner: the pipeline of a run, from standing to the result.

1. Ready: the CoM over the midpoint of the feet at the walking height, where the pattern
   generator starts (`standing_configuration`).
2. Perceive the target object (`Perception`: ``ideal``, ``noisy`` or ``camera``, at the
   perception settings' ``rate`` of simulated time) into the run's `Goal` (`Sensing`). A target
   the scene hides from the cameras (`Scenario.visible`) is taken to be at
   `Scenario.assumed_position` until first seen; that sighting asks for a replan.
3. Plan footsteps and the final posture for the goal's grasp point (Algorithm 1,
   `FootstepPlanner`); the initial plan is the first entry of ``replans``.
4. Phases on one `ControlLoop` (`locoman.scenarios.phases`): the walk, replanning online
   (`WalkPhase`), then the reach (`ReachPhase`), the scenario's watch judged after every
   period of both (`Watch`: a caught balloon); then the hand closes (one hand only) and the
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
physical poses. Scripted disturbances (`ObjectMove`, `StepDrift`) move the object and displace
the landings.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import asdict, dataclass

import numpy as np

from locoman.control.controller import WholeBodyController
from locoman.control.standing import standing_configuration
from locoman.errors import InvalidInput
from locoman.planning import Footstep, FootstepPlanner, Replanner
from locoman.robots import SIDES, Robot
from locoman.scenarios.disturbances import ObjectMove, StepDrift
from locoman.scenarios.loop import AfterGrasp, ControlLoop, Observer
from locoman.scenarios.perceive import Perception
from locoman.scenarios.phases.reach import ReachPhase
from locoman.scenarios.phases.walk import WalkPhase
from locoman.scenarios.phases.watch import Watch
from locoman.scenarios.recorder import Recorder
from locoman.scenarios.result import Replan, ReplanEvent, RunResult
from locoman.scenarios.scenario import Scenario
from locoman.scenarios.sensing import Sensing
from locoman.scenarios.settings import RunSettings
from locoman.sim.protocol import Simulator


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
) -> RunResult:
    """Run ``scenario`` on ``simulator`` (built with the scenario's objects), from half-sitting
    at the origin (see the module).

    Args:
        scenario, simulator: what runs where; ``sim_name`` is recorded in the result.
        perception: the target estimator (`make_estimator`).
        replan: the replanning strategy (`locoman.planning.replanner.STRATEGIES`).
        settings: how to run (`RunSettings()` when None).
        seed: seed of the perception noise and of the landing drift.
        move: the target object's scripted roll during the walk, if any.
        drift: scale of the landing errors [m, rad] (`StepDrift`).
        observers: called after every control period (`Observer`: a video, a progress bar).
    """
    settings = (RunSettings() if settings is None else settings).for_robot(simulator.robot)
    law = settings.control.law
    report = _Report(scenario, sim_name, perception, replan, law, drift, move, time.perf_counter())
    robot = simulator.robot
    recorder = Recorder(robot)
    # 1. ready
    q0 = ready(robot, settings.control.zc)
    simulator.reset(q0)
    start_feet = [recorder.sole_pose(q0, side) for side in SIDES]
    # 2. perceive
    sensing = _sensing(scenario, simulator, recorder, perception, settings, seed=seed, move=move)
    first = sensing.start()
    if first is None:
        truth = scenario.grasp_point(simulator.object_state(scenario.target_object))
        why = f"{perception} perception did not find the target at start"
        return report.failed(sensing, recorder, why, start_feet, truth, [])
    # 3. plan
    planner = FootstepPlanner(
        robot,
        com_margin=settings.planner.com_margin,
        step_margin=settings.planner.step_margin,
        joint_margin=settings.control.limit_margin,  # the posture reference is the plan's
    )
    plan = planner.plan(
        first.grasp_point,
        hand=scenario.hand,
        orientation=scenario.orientation,
        obstacles=first.ground,
    )
    initial = Replan(0.0, plan.timing_ms, "initial", steps=plan.steps, applied_at=0.0)
    if not plan.reached:
        why = f"plan {plan.status}: {plan.reason}"
        feet = list(plan.footsteps[:2])
        return report.failed(sensing, recorder, why, feet, first.grasp_point, [initial])
    # 4. phases
    control = settings.control
    controller = WholeBodyController(
        robot,
        hand=scenario.hand,
        law=control.law,
        gains=control.gains,
        dt=simulator.params.control_period,
        posture_threshold=control.posture_threshold,
    )
    loop = ControlLoop(
        simulator, controller, settings=control, recorder=recorder, observers=observers
    )
    loop.record(ReplanEvent(initial, plan))
    loop.watches.append(Watch(scenario, simulator))
    replanner = Replanner(planner, plan, strategy=replan, locked=min(1, plan.steps))
    walk = WalkPhase(loop, sensing, replanner, settings=settings, drift=StepDrift(drift, seed=seed))
    loop_start = time.perf_counter()
    verdict = loop.run(walk)
    reach = None
    if walk.done:
        sample, footprints = walk.generator.sample(), walk.generator.footprints
        reach = ReachPhase(loop, sensing, walk.plan, sample, footprints)
        verdict = loop.run(reach)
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
        else scenario.after_grasp(AfterGrasp(loop, reach.held(), grasped))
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
        footsteps_executed=[*plan.footsteps[:2], *loop.footsteps],
        replans=loop.replans,
        grasp_point=grasp_point,
        hand_activation=controller.hand_activation,
        grasped=grasped,
        measured=measured,
    )


@dataclass(frozen=True)
class _Report:
    """Makes the run's `RunResult`: what ran, when it started, and what was sensed and traced."""

    scenario: Scenario
    sim: str
    perception: str
    replan: str
    law: str
    drift: float
    move: ObjectMove | None
    wall_start: float  # `time.perf_counter` at the start [s]

    def result(self, sensing: Sensing, recorder: Recorder, **outcome: object) -> RunResult:
        """The run's result; frees the perception's rendering context."""
        perception = sensing.perception
        perception.close()
        latest = sensing.latest  # the ground obstacles of the latest goal, else the scene's
        obstacles = self.scenario.obstacles() if latest is None else latest.ground
        return RunResult(
            scenario=self.scenario.name,
            sim=self.sim,
            perception=self.perception,
            replan=self.replan,
            law=self.law,
            perception_updates=perception.updates,
            in_view=perception.in_view_fraction(),
            drift=self.drift,
            move=None if self.move is None else asdict(self.move),
            obstacles=tuple(obstacles),
            trace=recorder.trace(),
            wall_time=time.perf_counter() - self.wall_start,
            **outcome,  # type: ignore[arg-type]
        )

    def failed(
        self,
        sensing: Sensing,
        recorder: Recorder,
        reason: str,
        footsteps: list[Footstep],
        target: np.ndarray,
        replans: list[Replan],
    ) -> RunResult:
        """The result of a run that failed before walking."""
        return self.result(
            sensing,
            recorder,
            success=False,
            fell=False,
            fall_reason=None,
            reason=reason,
            task_error=math.inf,
            sim_time=0.0,
            real_time_factor=0.0,
            footsteps_executed=footsteps,
            replans=replans,
            grasp_point=target,
            hand_activation=None,
            grasped=False,
        )


def _sensing(
    scenario: Scenario,
    simulator: Simulator,
    recorder: Recorder,
    perception: str,
    settings: RunSettings,
    *,
    seed: int,
    move: ObjectMove | None,
) -> Sensing:
    """The run's perception ``perception`` of the scenario's target object, at the perception
    settings' rate, seeded by ``seed``, the object moved by ``move``."""
    target_object = next(o for o in scenario.objects() if o.name == scenario.target_object)
    eyes = Perception(
        perception,
        simulator,
        scenario.target_object,
        target=scenario.camera_target(),
        radius=float(getattr(target_object, "radius", 0.1)),
        rate=settings.perception.rate,
        seed=seed,
    )
    return Sensing(scenario, eyes, recorder, occluded=settings.perception.occluded, move=move)


def ready(robot: Robot, walk_height: float) -> np.ndarray:
    """(nq,) the standing configuration a run's walk starts from: the CoM over the midpoint
    of the feet at half-sitting, at ``walk_height`` [m]."""
    q_half = robot.half_sitting()
    feet = [Recorder(robot).sole_pose(q_half, side) for side in SIDES]
    middle = np.mean([[f.x, f.y] for f in feet], axis=0)
    try:
        return standing_configuration(
            robot, q_half, com=np.array([middle[0], middle[1], walk_height])
        )
    except InvalidInput as e:
        raise InvalidInput(f"walk_height {walk_height} m: {e}") from e


def _task_error(
    scenario: Scenario, simulator: Simulator, recorder: Recorder
) -> tuple[float, np.ndarray]:
    """Distance from the palm point (`palm_point`) to the grasp point in the simulated world
    [m], and that grasp point (3,) [m]."""
    palm = recorder.palm(simulator.q_measured(), scenario.hand)
    grasp_point = scenario.grasp_point(simulator.object_state(scenario.target_object))
    return float(np.linalg.norm(palm - grasp_point)), grasp_point
